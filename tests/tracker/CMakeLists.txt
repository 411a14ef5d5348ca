# SPDX-License-Identifier: GPL-3.0-or-later
sorter_add_catch_test(test_tracker_assignment SOURCES test_assignment.cpp LIBS sorter::tracking)
