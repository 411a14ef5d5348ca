# SPDX-License-Identifier: GPL-3.0-or-later
# What the record fixes write on a full disk (check_records.py).
sorter_scene_test(plugin.records.disk_full.np1 ${CMAKE_CURRENT_SOURCE_DIR}/check_records.py --scene disk_full --np 1)
sorter_scene_test(plugin.records.disk_full.np2 ${CMAKE_CURRENT_SOURCE_DIR}/check_records.py --scene disk_full --np 2)
set_tests_properties(plugin.records.disk_full.np2 PROPERTIES PROCESSORS 2)
