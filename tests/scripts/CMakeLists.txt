# SPDX-License-Identifier: GPL-3.0-or-later
# The scripts' unit tests, one Python unittest module each, run with Debian's Python (numpy,
# matplotlib), not one earlier on PATH: sorter_script_test(<ctest name> <module> [ENV...]).
function(sorter_script_test name module)
  add_test(NAME ${name} COMMAND /usr/bin/python3 -m unittest -v ${module}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(${name} PROPERTIES LABELS "unit" ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;${ARGN}")
endfunction()

sorter_script_test(evaluate_scripts test_evaluate)
sorter_script_test(run_study_script test_run_study)
sorter_script_test(catalogue_script test_catalogue)
sorter_script_test(massflow_script test_massflow)
sorter_script_test(dumps_script test_dumps)
sorter_script_test(crop_frames_script test_crop_frames)
sorter_script_test(help_scripts test_help)
sorter_script_test(progress_script test_progress)
sorter_script_test(processes_script test_processes)
sorter_script_test(programs_script test_programs SORTER_TEST_BUILD_DIR=${CMAKE_BINARY_DIR}
                   SORTER_TEST_HAS_LAUNCHER=$<TARGET_EXISTS:sorter-liggghts>)
sorter_script_test(sweep_tracker_script test_sweep_tracker SORTER_TEST_BUILD_DIR=${CMAKE_BINARY_DIR})
sorter_script_test(run_stability_script test_run_stability)
