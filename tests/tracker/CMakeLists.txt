# SPDX-License-Identifier: GPL-3.0-or-later
# The tests' own synthetic belt scene (unlabeled noisy frames with analytic ground truth).
add_library(sorter_synthetic_belt STATIC synthetic_belt.cpp)
target_link_libraries(sorter_synthetic_belt PUBLIC sorter::exchange)
sorter_target_warnings(sorter_synthetic_belt)

sorter_add_catch_test(test_tracker_kalman_filter SOURCES test_kalman_filter.cpp LIBS sorter::tracking)
sorter_add_catch_test(test_tracker_assignment SOURCES test_assignment.cpp LIBS sorter::tracking)
sorter_add_catch_test(test_tracker_association SOURCES test_association.cpp LIBS sorter::tracking)
sorter_add_catch_test(test_tracker_track_manager SOURCES test_track_manager.cpp LIBS sorter::tracking)
sorter_add_catch_test(test_tracker_prediction SOURCES test_prediction.cpp LIBS sorter::tracking)
sorter_add_catch_test(test_tracker_options SOURCES test_options.cpp LIBS sorter::tracking)
sorter_add_catch_test(test_tracker_tracker SOURCES test_tracker.cpp LIBS sorter::tracking)
sorter_add_catch_test(test_tracker_daemon SOURCES test_daemon.cpp LIBS sorter::tracking sorter_synthetic_belt)
sorter_add_catch_test(test_tracker_belt_scene SOURCES test_belt_scene.cpp LIBS sorter::tracking sorter_synthetic_belt)
