# SPDX-License-Identifier: GPL-3.0-or-later
# The nozzle bar's pure components (drag law, jet field, valve schedule), unit-tested alone.
set(plugin_src ${PROJECT_SOURCE_DIR}/liggghts-plugin/src)
add_library(sorter_nozzlebar_core STATIC
  ${plugin_src}/drag_law.cpp
  ${plugin_src}/jet_field.cpp
  ${plugin_src}/valve_schedule.cpp)
target_include_directories(sorter_nozzlebar_core PUBLIC ${plugin_src})
target_link_libraries(sorter_nozzlebar_core PUBLIC sorter::exchange)
sorter_target_warnings(sorter_nozzlebar_core)

sorter_add_catch_test(test_nozzlebar_units
  SOURCES test_drag_law.cpp test_jet_field.cpp test_valve_schedule.cpp
  LIBS sorter_nozzlebar_core)
