# SPDX-License-Identifier: GPL-3.0-or-later
# The coupled scene: sorter/camera and sorter/nozzlebar in LIGGGHTS against the real
# `sorter-tracker serve` (see check_coupled.py for what it asserts).
if(TARGET sorter-tracker)
  set(_coupled ${SORTER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_coupled.py --launcher ${SORTER_LIGGGHTS}
               --tracker $<TARGET_FILE:sorter-tracker> --mpiexec ${MPIEXEC_EXECUTABLE})
  add_test(NAME plugin.coupled.sort COMMAND ${_coupled} --work ${CMAKE_CURRENT_BINARY_DIR}/np1)
  set_tests_properties(plugin.coupled.sort PROPERTIES LABELS "plugin;scene" TIMEOUT 120)
  # 15000 steps on 2 ranks: about 3 s on an idle 2-core machine, but a minute when the cores are
  # shared (every step synchronises the ranks), hence "long".
  add_test(NAME plugin.coupled.sort_np2 COMMAND ${_coupled} --np 2 --work ${CMAKE_CURRENT_BINARY_DIR}/np2)
  set_tests_properties(plugin.coupled.sort_np2 PROPERTIES LABELS "plugin;scene;long" TIMEOUT 300 PROCESSORS 2)
else()
  message(STATUS "tests/plugin/coupled: no sorter-tracker target, coupled scene test not registered")
endif()
