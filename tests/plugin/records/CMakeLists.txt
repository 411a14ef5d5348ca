# SPDX-License-Identifier: GPL-3.0-or-later
# What the record fixes write on a full disk, when the run stops on an error, and when it continues
# from a checkpoint (check_records.py); the state the fixes keep in restart files.
sorter_add_catch_test(test_restart_state SOURCES test_restart_state.cpp LIBS sorter_liggghts_plugin)
foreach(scene disk_full error_exit camera_timeout checkpoint)
  sorter_scene_test(plugin.records.${scene}.np1 ${CMAKE_CURRENT_SOURCE_DIR}/check_records.py --scene ${scene} --np 1)
  sorter_scene_test(plugin.records.${scene}.np2 ${CMAKE_CURRENT_SOURCE_DIR}/check_records.py --scene ${scene} --np 2)
  set_tests_properties(plugin.records.${scene}.np2 PROPERTIES PROCESSORS 2)
endforeach()
# Ten runs each (five record fixes, two ways to fill the disk): 26 s on 2 ranks at load 4, past
# the default 120 s at load 6.
set_tests_properties(plugin.records.disk_full.np1 plugin.records.disk_full.np2 PROPERTIES TIMEOUT 300)
sorter_scene_test(plugin.records.abort.np1 ${CMAKE_CURRENT_SOURCE_DIR}/check_records.py --scene abort --np 1)
