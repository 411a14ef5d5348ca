# SPDX-License-Identifier: GPL-3.0-or-later
# The tests' own synthetic belt scene (unlabeled noisy frames with analytic ground truth).
add_library(sorter_synthetic_belt STATIC synthetic_belt.cpp)
target_link_libraries(sorter_synthetic_belt PUBLIC sorter::exchange)
sorter_target_warnings(sorter_synthetic_belt)

sorter_add_catch_test(test_tracker_kalman_filter SOURCES test_kalman_filter.cpp LIBS sorter::tracking)
sorter_add_catch_test(test_tracker_measurement_noise SOURCES test_measurement_noise.cpp LIBS sorter::tracking)
sorter_add_catch_test(test_tracker_motion_filter SOURCES test_motion_filter.cpp LIBS sorter::tracking)
sorter_add_catch_test(test_tracker_imm_filter SOURCES test_imm_filter.cpp LIBS sorter::tracking)
sorter_add_catch_test(test_tracker_relaxation_filter SOURCES test_relaxation_filter.cpp LIBS sorter::tracking)
sorter_add_catch_test(test_tracker_assignment SOURCES test_assignment.cpp LIBS sorter::tracking)
sorter_add_catch_test(test_tracker_association SOURCES test_association.cpp LIBS sorter::tracking)
sorter_add_catch_test(test_tracker_coincidence SOURCES test_coincidence.cpp LIBS sorter::tracking)
sorter_add_catch_test(test_tracker_track_manager SOURCES test_track_manager.cpp LIBS sorter::tracking)
sorter_add_catch_test(test_tracker_flight SOURCES test_flight.cpp LIBS sorter::tracking)
sorter_add_catch_test(test_tracker_prediction SOURCES test_prediction.cpp LIBS sorter::tracking)
sorter_add_catch_test(test_tracker_options SOURCES test_options.cpp LIBS sorter::tracking)
sorter_add_catch_test(test_tracker_tracker SOURCES test_tracker.cpp LIBS sorter::tracking)
sorter_add_catch_test(test_tracker_daemon SOURCES test_daemon.cpp LIBS sorter::tracking sorter_synthetic_belt)
target_compile_definitions(test_tracker_daemon PRIVATE SORTER_TRACKER_EXECUTABLE="$<TARGET_FILE:sorter-tracker>")
add_dependencies(test_tracker_daemon sorter-tracker)
sorter_add_catch_test(test_tracker_belt_scene SOURCES test_belt_scene.cpp LIBS sorter::tracking sorter_synthetic_belt)

# The executable itself: --help documents the options, bad command lines exit 2, run errors 1.
add_test(NAME sorter_tracker_help COMMAND sorter-tracker --help)
set_tests_properties(sorter_tracker_help PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "--bar-x M.*\\[the scene's\\].*--window-x-max M.*\\[--belt-end-x\\].*--duration S.*\\[0.005\\]")
if(TARGET sorter-bench-tracker)
  # The benchmark answers --help with its usage and exit status 0, as every program here does.
  add_test(NAME sorter_bench_tracker_help
           COMMAND sh -c "\"$0\" --help | grep -q 'usage: sorter-bench-tracker' && \"$0\" --help > /dev/null"
                   $<TARGET_FILE:sorter-bench-tracker>)
  set_tests_properties(sorter_bench_tracker_help PROPERTIES LABELS unit)
endif()
add_test(NAME sorter_tracker_bad_option COMMAND sorter-tracker replay . --bar-y 1)
set_tests_properties(sorter_tracker_bad_option PROPERTIES LABELS unit WILL_FAIL TRUE)
# A run error (status 1, the directory named), in a scene: the tracker has no geometry of its own.
set(SORTER_TEST_SCENE --bar-x 0.075 --aim-z 0 --jet-dir-x 0 --jet-dir-z 1 --belt-end-x 0 --release-z 0 --nozzles 16
    --y-min -0.09 --y-max 0.09 --belt-speed 1.1)
add_test(NAME sorter_tracker_missing_directory
         COMMAND sh -c "out=$(\"$0\" \"$@\" 2>&1); status=$?; echo \"$out\"; \
test $status -eq 1 && case \"$out\" in *no-such-frames*'is not a directory'*) true ;; *) false ;; esac"
                 $<TARGET_FILE:sorter-tracker> replay ${CMAKE_CURRENT_BINARY_DIR}/no-such-frames ${SORTER_TEST_SCENE})
set_tests_properties(sorter_tracker_missing_directory PROPERTIES LABELS unit)
# Without the scene: a bad command line (status 2) that names what is missing.
add_test(NAME sorter_tracker_without_scene
         COMMAND sh -c "out=$(\"$0\" replay . 2>&1); status=$?; echo \"$out\"; \
test $status -eq 2 && case \"$out\" in *'geometry is missing: --bar-x'*--belt-speed*) true ;; *) false ;; esac"
                 $<TARGET_FILE:sorter-tracker>)
set_tests_properties(sorter_tracker_without_scene PROPERTIES LABELS unit)
# A value outside its option's range is a bad command line too: status 2, the option named.
add_test(NAME sorter_tracker_range_error
         COMMAND sh -c "out=$(\"$0\" replay . --eject-color 300 2>&1); status=$?; echo \"$out\"; \
test $status -eq 2 && case \"$out\" in *--eject-color*255*300*) true ;; *) false ;; esac" $<TARGET_FILE:sorter-tracker>)
set_tests_properties(sorter_tracker_range_error PROPERTIES LABELS unit)
