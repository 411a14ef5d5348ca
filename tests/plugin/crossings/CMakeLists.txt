# SPDX-License-Identifier: GPL-3.0-or-later
foreach(scene belt_spheres free_flight belt_clumps)
  foreach(np 1 2)
    set(name plugin.crossings.${scene}.np${np})
    add_test(NAME ${name}
             COMMAND ${SORTER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_crossings.py --scene ${scene} --np ${np}
                     --launcher ${SORTER_LIGGGHTS} --mpiexec ${SORTER_MPIEXEC}
                     --workdir ${CMAKE_CURRENT_BINARY_DIR}/${scene}_np${np})
    set_tests_properties(${name} PROPERTIES LABELS "plugin;scene" TIMEOUT 120)
  endforeach()
endforeach()
