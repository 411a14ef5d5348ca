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

file(GLOB _plugin_test_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT _plugin_test_dirs)
foreach(dir IN LISTS _plugin_test_dirs)
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
