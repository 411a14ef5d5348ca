# SPDX-License-Identifier: GPL-3.0-or-later
# The tracker: one component per job (DESIGN §4, paper section 2.2), then the daemon.
add_library(sorter_tracking STATIC
  src/kalman_filter.cpp
  src/assignment.cpp)
add_library(sorter::tracking ALIAS sorter_tracking)
target_include_directories(sorter_tracking PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sorter_tracking PUBLIC Eigen3::Eigen sorter::exchange)
sorter_target_warnings(sorter_tracking)
