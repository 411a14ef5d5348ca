# SPDX-License-Identifier: GPL-3.0-or-later
sorter_scene_pair(plugin.predict.example ${CMAKE_CURRENT_SOURCE_DIR}/check_predict.py --scene example)
sorter_scene_pair(plugin.predict.jets ${CMAKE_CURRENT_SOURCE_DIR}/check_predict.py --scene jets)
sorter_scene_pair(plugin.predict.neighbour ${CMAKE_CURRENT_SOURCE_DIR}/check_predict.py --scene neighbour)
sorter_scene_pair(plugin.predict.noise ${CMAKE_CURRENT_SOURCE_DIR}/check_predict.py --scene noise)
sorter_scene_test(plugin.predict.bad_input ${CMAKE_CURRENT_SOURCE_DIR}/check_predict.py --scene bad_input)

sorter_add_catch_test(plugin_predict_units SOURCES test_crossings_file.cpp LIBS sorter_liggghts_plugin
                      LABELS "unit;plugin")
