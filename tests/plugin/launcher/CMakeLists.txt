# SPDX-License-Identifier: GPL-3.0-or-later
find_program(LIGGGHTS_EXECUTABLE liggghts DOC "Debian's liggghts, to compare the launcher with")

sorter_add_catch_test(plugin_launcher_units SOURCES test_help_text.cpp test_liggghts_version.cpp
                      test_style_registration.cpp LIBS sorter_liggghts_plugin LABELS "unit;plugin")

foreach(what help options clear screen_none version)
  if(what MATCHES "help|options" AND NOT LIGGGHTS_EXECUTABLE)
    continue()
  endif()
  sorter_scene_test(plugin.launcher.${what} ${CMAKE_CURRENT_SOURCE_DIR}/check_launcher.py --test ${what}
                    --liggghts ${LIGGGHTS_EXECUTABLE} --library ${LIGGGHTS_LIBRARY})
endforeach()
set_tests_properties(plugin.launcher.screen_none PROPERTIES PROCESSORS 2)
