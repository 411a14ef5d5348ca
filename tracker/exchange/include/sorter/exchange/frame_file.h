// SPDX-License-Identifier: GPL-3.0-or-later
// The camera-window frame file (docs/protocol.md, 'Frame files'): what the DEM sees, what the tracker reads.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace sorter::exchange {

/// One particle as a camera sees it: centre, colour class, and optionally its bounding box.
struct Detection {
  double x = 0.0;         ///< [m], along the belt, belt end at 0
  double y = 0.0;         ///< [m], across the belt
  int color = 0;          ///< 0 = accept (blue), 1 = reject (red); other classes allowed
  double extent_x = 0.0;  ///< bounding-box size along x [m] (only when Frame::has_extents)
  double extent_y = 0.0;  ///< bounding-box size along y [m]
};

// The ranges a reader accepts (docs/protocol.md, 'Frame files'): far beyond any camera's, so
// that nothing downstream can overflow or lose the digits a valve's timing needs.
constexpr double max_abs_coordinate = 1e6;  ///< |x|, |y| [m]
constexpr double max_extent = 1e6;          ///< extent_x, extent_y [m], from 0
constexpr double max_abs_time = 1e10;       ///< |t| [s]

struct Frame {
  long index = 0;
  double time = 0.0;
  bool has_extents = false;  ///< 5-column lines instead of 3
  std::vector<Detection> detections;
};

/// "frame_%08d.txt"
std::string frame_file_name(long index);

/// Writes the frame in its normative text form. Throws std::invalid_argument on a NaN.
std::string format_frame(const Frame& frame);

/// Parses a frame; `source` names the file in error messages. Throws FormatError.
Frame parse_frame(std::string_view text, const std::string& source);

}  // namespace sorter::exchange
