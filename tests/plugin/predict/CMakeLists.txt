# SPDX-License-Identifier: GPL-3.0-or-later
foreach(np 1 2)
  add_test(NAME plugin.predict.example.np${np}
           COMMAND ${SORTER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_predict.py --scene example --np ${np}
                   --launcher ${SORTER_LIGGGHTS} --mpiexec ${SORTER_MPIEXEC}
                   --workdir ${CMAKE_CURRENT_BINARY_DIR}/example_np${np})
  set_tests_properties(plugin.predict.example.np${np} PROPERTIES LABELS "plugin;scene" TIMEOUT 120)
endforeach()

add_test(NAME plugin.predict.bad_input
         COMMAND ${SORTER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_predict.py --scene bad_input
                 --launcher ${SORTER_LIGGGHTS} --workdir ${CMAKE_CURRENT_BINARY_DIR}/bad_input)
set_tests_properties(plugin.predict.bad_input PROPERTIES LABELS "plugin;scene" TIMEOUT 120)

sorter_add_catch_test(plugin_predict_units SOURCES test_crossings_file.cpp LIBS sorter_liggghts_plugin
                      LABELS "unit;plugin")
