# SPDX-License-Identifier: GPL-3.0-or-later
# Benchmarks (programs, not tests): see docs/benchmarks.md, section "Tracker".
add_executable(sorter-bench-tracker bench_tracker.cpp)
target_link_libraries(sorter-bench-tracker PRIVATE sorter::tracking)
target_compile_definitions(sorter-bench-tracker PRIVATE
  SORTER_SCIPY_HELPER="${CMAKE_CURRENT_SOURCE_DIR}/scipy_assignment.py")
sorter_target_warnings(sorter-bench-tracker)
