# SPDX-License-Identifier: GPL-3.0-or-later
add_library(sorter_exchange STATIC
  src/text_format.cpp
  src/frame_file.cpp
  src/nozzle_file.cpp
  src/exchange_directory.cpp)
add_library(sorter::exchange ALIAS sorter_exchange)
target_include_directories(sorter_exchange PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sorter_exchange PUBLIC Boost::filesystem)
sorter_target_warnings(sorter_exchange)
