# SPDX-License-Identifier: GPL-3.0-or-later
# sorter/nozzlebar: unit tests of its pure components (drag law, jet field, valve schedule), linked
# from the same library as the launcher, and scene tests through the launcher.
sorter_add_catch_test(test_nozzlebar_units
  SOURCES test_drag_law.cpp test_jet_field.cpp test_valve_schedule.cpp
  LIBS sorter_liggghts_plugin)
