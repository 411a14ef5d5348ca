# SPDX-License-Identifier: GPL-3.0-or-later
# sorter/nozzlebar: unit tests of its pure components (drag law and its integration over a step, jet
# field, valve schedule), linked from the same library as the launcher, and scene tests through the
# launcher.
sorter_add_catch_test(test_nozzlebar_units
  SOURCES test_drag_law.cpp test_drag_step.cpp test_jet_field.cpp test_valve_schedule.cpp
  LIBS sorter_liggghts_plugin)

foreach(scene relax_sphere relax_sphere_stiff relax_clump relax_clump_stiff valve_timing parallel bad_input)
  set(name plugin.nozzlebar.${scene})
  add_test(NAME ${name}
           COMMAND ${SORTER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_nozzlebar.py --scene ${scene}
                   --launcher ${SORTER_LIGGGHTS} --mpiexec ${SORTER_MPIEXEC}
                   --workdir ${CMAKE_CURRENT_BINARY_DIR}/${scene})
  set_tests_properties(${name} PROPERTIES LABELS "plugin;scene" TIMEOUT 120)
endforeach()
set_tests_properties(plugin.nozzlebar.parallel PROPERTIES PROCESSORS 2)
