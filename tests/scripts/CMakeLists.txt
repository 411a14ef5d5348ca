# SPDX-License-Identifier: GPL-3.0-or-later
# The evaluation scripts run with Debian's Python (numpy, matplotlib), not one earlier on PATH.
add_test(NAME evaluate_scripts COMMAND /usr/bin/python3 -m unittest -v test_evaluate
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(evaluate_scripts PROPERTIES LABELS "unit" ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
add_test(NAME run_study_script COMMAND /usr/bin/python3 -m unittest -v test_run_study
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(run_study_script PROPERTIES LABELS "unit" ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
add_test(NAME catalogue_script COMMAND /usr/bin/python3 -m unittest -v test_catalogue
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(catalogue_script PROPERTIES LABELS "unit" ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
add_test(NAME massflow_script COMMAND /usr/bin/python3 -m unittest -v test_massflow
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(massflow_script PROPERTIES LABELS "unit" ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
add_test(NAME dumps_script COMMAND /usr/bin/python3 -m unittest -v test_dumps
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(dumps_script PROPERTIES LABELS "unit" ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
add_test(NAME crop_frames_script COMMAND /usr/bin/python3 -m unittest -v test_crop_frames
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(crop_frames_script PROPERTIES LABELS "unit" ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
add_test(NAME help_scripts COMMAND /usr/bin/python3 -m unittest -v test_help
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(help_scripts PROPERTIES LABELS "unit" ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
add_test(NAME progress_script COMMAND /usr/bin/python3 -m unittest -v test_progress
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(progress_script PROPERTIES LABELS "unit" ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
add_test(NAME programs_script COMMAND /usr/bin/python3 -m unittest -v test_programs
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(programs_script PROPERTIES LABELS "unit"
                     ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;SORTER_TEST_BUILD_DIR=${CMAKE_BINARY_DIR}")
