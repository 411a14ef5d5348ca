# SPDX-License-Identifier: GPL-3.0-or-later
# Tests of the LIGGGHTS plugin: one subdirectory per style (or per launcher aspect), each with its own
# CMakeLists.txt, picked up here so that adding tests never means editing this file.
#
# Scene tests run real LIGGGHTS through the launcher; they get these variables:
#   SORTER_LIGGGHTS   path of the sorter-liggghts executable
#   SORTER_MPIEXEC    mpiexec (scene scripts add --allow-run-as-root when run as root)
set(SORTER_LIGGGHTS $<TARGET_FILE:sorter-liggghts>)
set(SORTER_MPIEXEC ${MPIEXEC_EXECUTABLE})
set(SORTER_PYTHON /usr/bin/python3)

# sorter_scene_test(NAME SCRIPT ARGS...): a scene test run by SCRIPT (python3) with ARGS and the
# launcher, in its own work directory.
function(sorter_scene_test name script)
  add_test(NAME ${name}
           COMMAND ${SORTER_PYTHON} ${script} ${ARGN} --launcher ${SORTER_LIGGGHTS} --mpiexec ${SORTER_MPIEXEC}
                   --workdir ${CMAKE_CURRENT_BINARY_DIR}/${name})
  set_tests_properties(${name} PROPERTIES LABELS "plugin;scene" TIMEOUT 120)
endfunction()

# sorter_scene_pair(PREFIX SCRIPT ARGS...): PREFIX.np1 on one rank and PREFIX.np2 on two ranks, which
# also compares its output with that of PREFIX.np1 (a CTest fixture, so the serial run is not repeated).
# SCRIPT takes --np N and --serial-dir DIR (scene_runner.arguments) and runs in WORKDIR/npN.
function(sorter_scene_pair prefix script)
  sorter_scene_test(${prefix}.np1 ${script} ${ARGN} --np 1)
  set_tests_properties(${prefix}.np1 PROPERTIES FIXTURES_SETUP ${prefix}.serial)
  sorter_scene_test(${prefix}.np2 ${script} ${ARGN} --np 2 --serial-dir ${CMAKE_CURRENT_BINARY_DIR}/${prefix}.np1/np1)
  set_tests_properties(${prefix}.np2 PROPERTIES FIXTURES_REQUIRED ${prefix}.serial PROCESSORS 2)
endfunction()

file(GLOB _plugin_test_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT _plugin_test_dirs)
foreach(dir IN LISTS _plugin_test_dirs)
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
