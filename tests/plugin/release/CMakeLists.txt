# SPDX-License-Identifier: GPL-3.0-or-later
sorter_scene_pair(plugin.release.stages ${CMAKE_CURRENT_SOURCE_DIR}/check_release.py --scene stages)
sorter_scene_test(plugin.release.bad_input ${CMAKE_CURRENT_SOURCE_DIR}/check_release.py --scene bad_input)

sorter_add_catch_test(plugin_release_units SOURCES test_departure_record.cpp test_hand_over.cpp LIBS sorter_liggghts_plugin
                      LABELS "unit;plugin")
sorter_scene_pair(plugin.release.contacts ${CMAKE_CURRENT_SOURCE_DIR}/check_release.py --scene contacts)
