# SPDX-License-Identifier: GPL-3.0-or-later
sorter_add_catch_test(exchange_tests
  SOURCES test_text_format.cpp test_frame_file.cpp test_nozzle_file.cpp test_exchange_directory.cpp
  LIBS sorter::exchange)

# Two processes in lock-step over 10,000 frames: no torn, missed or repeated read.
add_executable(exchange_stress exchange_stress.cpp)
target_link_libraries(exchange_stress PRIVATE sorter::exchange)
sorter_target_warnings(exchange_stress)
add_test(NAME exchange_stress_10000_frames COMMAND exchange_stress 10000)
set_tests_properties(exchange_stress_10000_frames PROPERTIES LABELS "integration" TIMEOUT 300)
