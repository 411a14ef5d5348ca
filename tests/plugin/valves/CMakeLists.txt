# SPDX-License-Identifier: GPL-3.0-or-later
sorter_scene_pair(plugin.valves.example ${CMAKE_CURRENT_SOURCE_DIR}/check_valves.py --scene example)
sorter_scene_test(plugin.valves.bad_input ${CMAKE_CURRENT_SOURCE_DIR}/check_valves.py --scene bad_input)
