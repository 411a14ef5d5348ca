# SPDX-License-Identifier: GPL-3.0-or-later
include(Catch)

# One Catch2 main for every unit-test executable.
add_library(sorter_catch_main STATIC catch_main.cpp)
target_link_libraries(sorter_catch_main PUBLIC Catch2::Catch2)

# sorter_add_catch_test(NAME SOURCES... LIBS ...) builds a test executable and registers its cases.
function(sorter_add_catch_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE sorter_catch_main ${ARG_LIBS})
  sorter_target_warnings(${name})
  set(labels unit)
  if(ARG_LABELS)
    set(labels ${ARG_LABELS})
  endif()
  # --warn NoTests: a name CTest cannot pass back to Catch (a ";" splits it) must fail, not run nothing.
  catch_discover_tests(${name} EXTRA_ARGS --warn NoTests PROPERTIES LABELS "${labels}")
endfunction()

foreach(area exchange tracker plugin openfoam cases scripts docs fuzz)
  # The plugin's tests need the plugin: a tracker-only build (-DSORTER_BUILD_PLUGIN=OFF) skips them.
  if(area STREQUAL "plugin" AND NOT TARGET sorter-liggghts)
    message(STATUS "tests/plugin: no sorter-liggghts in this build (SORTER_BUILD_PLUGIN=OFF), skipped")
    continue()
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
