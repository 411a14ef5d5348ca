# SPDX-License-Identifier: GPL-3.0-or-later
# The coupling protocol (docs/protocol.md), shared by the tracker and the LIGGGHTS plugin.
add_subdirectory(exchange)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tracking/CMakeLists.txt)
  add_subdirectory(tracking)
endif()
