# SPDX-License-Identifier: GPL-3.0-or-later
sorter_scene_test(plugin.clock.restart.np1 ${CMAKE_CURRENT_SOURCE_DIR}/check_clock.py --scene restart --np 1)
sorter_scene_test(plugin.clock.restart.np2 ${CMAKE_CURRENT_SOURCE_DIR}/check_clock.py --scene restart --np 2)
sorter_scene_test(plugin.clock.bad_input ${CMAKE_CURRENT_SOURCE_DIR}/check_clock.py --scene bad_input)
set_tests_properties(plugin.clock.restart.np2 PROPERTIES PROCESSORS 2)
