# SPDX-License-Identifier: GPL-3.0-or-later
# Tests of the sorter scenes (cases/, scripts/ of the cases). Fast by default; the
# validation runs are documented results (docs/cases.md), not tests.

sorter_add_catch_test(test_cases_templates SOURCES test_templates.cpp)
target_compile_definitions(test_cases_templates PRIVATE SORTER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The scenes run through the project's launcher once it exists, else Debian's liggghts.
if(TARGET sorter-liggghts)
  set(cases_launcher $<TARGET_FILE:sorter-liggghts>)
else()
  find_program(cases_launcher liggghts)
endif()
find_program(cases_python3 python3 PATHS /usr/bin NO_DEFAULT_PATH)

if(cases_launcher AND cases_python3)
  set(cases_env "SORTER_LIGGGHTS=${cases_launcher}")
  add_test(NAME cases_tiny_scene
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run-tiny-scene ${CMAKE_CURRENT_BINARY_DIR}/tiny-scene)
  add_test(NAME cases_drop_restitution
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run-drop-test ${CMAKE_CURRENT_BINARY_DIR}/drop)
  add_test(NAME cases_bad_input
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run-bad-input ${CMAKE_CURRENT_BINARY_DIR}/bad-input)
  # Bodies thrown against the hood's lining at 16 m/s: the scene step resolves the contact.
  add_test(NAME cases_hood_impact
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run-hood-impact-test ${CMAKE_CURRENT_BINARY_DIR}/hood-impact)
  # A run stopped with SIGTERM keeps its records and says "interrupted" in run.json.
  add_test(NAME cases_run_interrupted
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run-interrupt-test ${CMAKE_CURRENT_BINARY_DIR}/interrupt)
  set_tests_properties(cases_tiny_scene cases_drop_restitution cases_bad_input cases_run_interrupted cases_hood_impact
                       PROPERTIES LABELS "cases;scene" ENVIRONMENT "${cases_env}")
  set_tests_properties(cases_tiny_scene PROPERTIES TIMEOUT 300)
  if(TARGET sorter-liggghts)
    # The hook points with the project's fixes: crossings and separation records appear.
    add_test(NAME cases_tiny_scene_hooks
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run-tiny-scene ${CMAKE_CURRENT_BINARY_DIR}/tiny-scene-hooks --hooks)
    set_tests_properties(cases_tiny_scene_hooks PROPERTIES LABELS "cases;scene" ENVIRONMENT "${cases_env}" TIMEOUT 300)
    # Deflected bodies end in the reject compartment under the hood, none leaves the volume.
    add_test(NAME cases_hood
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run-hood-test ${CMAKE_CURRENT_BINARY_DIR}/hood)
    set_tests_properties(cases_hood PROPERTIES LABELS "cases;scene" ENVIRONMENT "${cases_env}" TIMEOUT 300)
    # Runs sharing a fork continue the run that made it (run-case --fork), on 1 and 2 ranks.
    add_test(NAME cases_fork COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run-fork-test ${CMAKE_CURRENT_BINARY_DIR}/fork)
    add_test(NAME cases_fork_np2
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run-fork-test ${CMAKE_CURRENT_BINARY_DIR}/fork-np2 --np 2)
    set_tests_properties(cases_fork cases_fork_np2 PROPERTIES LABELS "cases;scene" ENVIRONMENT "${cases_env}" TIMEOUT 420)
    set_tests_properties(cases_fork_np2 PROPERTIES PROCESSORS 2)
    # A flight stage continues its ground truth exactly with every valve closed, and sorts with
    # the openings each model decided from it (run-case --staged).
    add_test(NAME cases_staged COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run-staged-test ${CMAKE_CURRENT_BINARY_DIR}/staged)
    set_tests_properties(cases_staged PROPERTIES LABELS "cases;scene" TIMEOUT 600
                         ENVIRONMENT "${cases_env};SORTER_TRACKER=$<TARGET_FILE:sorter-tracker>")
    # A run killed outright continues from its checkpoint (run-case --resume), on 1 and 2 ranks; on one,
    # a ground truth with every record hook too.
    add_test(NAME cases_checkpoint
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run-checkpoint-test ${CMAKE_CURRENT_BINARY_DIR}/checkpoint)
    add_test(NAME cases_checkpoint_np2
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run-checkpoint-test ${CMAKE_CURRENT_BINARY_DIR}/checkpoint-np2 --np 2)
    set_tests_properties(cases_checkpoint cases_checkpoint_np2
                         PROPERTIES LABELS "cases;scene" ENVIRONMENT "${cases_env}" TIMEOUT 300)
    set_tests_properties(cases_checkpoint PROPERTIES TIMEOUT 900)
    set_tests_properties(cases_checkpoint_np2 PROPERTIES PROCESSORS 2)
  endif()
  set_tests_properties(cases_drop_restitution cases_bad_input cases_run_interrupted cases_hood_impact
                       PROPERTIES TIMEOUT 120)
else()
  message(STATUS "cases: no liggghts or /usr/bin/python3 found, scene tests skipped")
endif()
