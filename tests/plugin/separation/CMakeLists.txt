# SPDX-License-Identifier: GPL-3.0-or-later
sorter_scene_pair(plugin.separation.sorting ${CMAKE_CURRENT_SOURCE_DIR}/check_separation.py --scene sorting)
sorter_scene_test(plugin.separation.bad_input ${CMAKE_CURRENT_SOURCE_DIR}/check_separation.py --scene bad_input)
