# SPDX-License-Identifier: GPL-3.0-or-later
foreach(scene belt_spheres free_flight belt_clumps)
  sorter_scene_pair(plugin.crossings.${scene} ${CMAKE_CURRENT_SOURCE_DIR}/check_crossings.py --scene ${scene})
endforeach()
sorter_scene_test(plugin.crossings.bad_input ${CMAKE_CURRENT_SOURCE_DIR}/check_crossings.py --scene bad_input)
