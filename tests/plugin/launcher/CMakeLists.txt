# SPDX-License-Identifier: GPL-3.0-or-later
find_program(LIGGGHTS_EXECUTABLE liggghts DOC "Debian's liggghts, to compare the launcher with")

sorter_add_catch_test(plugin_launcher_units SOURCES test_help_text.cpp test_liggghts_version.cpp
                      LIBS sorter_liggghts_plugin LABELS "unit;plugin")

foreach(what help options clear version)
  if(what MATCHES "help|options" AND NOT LIGGGHTS_EXECUTABLE)
    continue()
  endif()
  add_test(NAME plugin.launcher.${what}
           COMMAND ${SORTER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_launcher.py --test ${what}
                   --launcher ${SORTER_LIGGGHTS} --liggghts ${LIGGGHTS_EXECUTABLE} --library ${LIGGGHTS_LIBRARY}
                   --workdir ${CMAKE_CURRENT_BINARY_DIR}/${what})
  set_tests_properties(plugin.launcher.${what} PROPERTIES LABELS "plugin;scene" TIMEOUT 120)
endforeach()
