# SPDX-License-Identifier: GPL-3.0-or-later
# The tracker: one component per job (docs/tracker.md, paper section 2.2), then the daemon.
add_library(sorter_tracking STATIC
  src/kalman_filter.cpp
  src/measurement_noise.cpp
  src/motion_filter.cpp
  src/imm_filter.cpp
  src/relaxation_filter.cpp
  src/assignment.cpp
  src/coincidence.cpp
  src/association.cpp
  src/track_manager.cpp
  src/flight.cpp
  src/prediction.cpp
  src/tracker.cpp
  src/options.cpp
  src/daemon.cpp)
add_library(sorter::tracking ALIAS sorter_tracking)
target_include_directories(sorter_tracking PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sorter_tracking PUBLIC Eigen3::Eigen sorter::exchange)
sorter_target_warnings(sorter_tracking)

add_executable(sorter-tracker src/main.cpp)
target_link_libraries(sorter-tracker PRIVATE sorter::tracking)
sorter_target_warnings(sorter-tracker)
install(TARGETS sorter-tracker RUNTIME DESTINATION bin)

if(SORTER_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/../bench/CMakeLists.txt)
  add_subdirectory(../bench ${CMAKE_CURRENT_BINARY_DIR}/bench)
endif()
