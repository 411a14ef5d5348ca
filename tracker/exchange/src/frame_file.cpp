// SPDX-License-Identifier: GPL-3.0-or-later
#include "sorter/exchange/frame_file.h"

#include <cstdio>

#include "sorter/exchange/text_format.h"

namespace sorter::exchange {

namespace {
constexpr int position_decimals = 7;  // 0.1 µm, far below any camera's resolution
constexpr int time_decimals = 9;      // 1 ns
}  // namespace

std::string frame_file_name(long index) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%08ld.txt", index);
  return name;
}

std::string format_frame(const Frame& frame) {
  std::string out;
  out.reserve(64 + frame.detections.size() * (frame.has_extents ? 56 : 28));
  out += "frame " + std::to_string(frame.index) + "\n";
  out += "time " + format_fixed(frame.time, time_decimals) + "\n";
  out += "count " + std::to_string(frame.detections.size()) + "\n";
  for (const Detection& d : frame.detections) {
    out += format_fixed(d.x, position_decimals);
    out += ' ';
    out += format_fixed(d.y, position_decimals);
    out += ' ';
    out += std::to_string(d.color);
    if (frame.has_extents) {
      out += ' ';
      out += format_fixed(d.extent_x, position_decimals);
      out += ' ';
      out += format_fixed(d.extent_y, position_decimals);
    }
    out += '\n';
  }
  return out;
}

Frame parse_frame(std::string_view text, const std::string& source) {
  LineReader reader(text, source);
  Frame frame;
  frame.index = reader.integer(reader.expect_keyword_line("frame"), "the frame number");
  if (frame.index < 0) reader.fail("expected a frame number >= 0");
  frame.time = reader.number_in_range(reader.expect_keyword_line("time"), "the frame time [s]", -max_abs_time,
                                       max_abs_time);
  const long count = reader.integer(reader.expect_keyword_line("count"), "the particle count");
  if (count < 0) reader.fail("expected a particle count >= 0");
  reader.expect_room_for(count, "particle lines");

  frame.detections.reserve(static_cast<std::size_t>(count));  // bounded by the text's size now
  std::size_t columns = 0;
  for (long row = 0; row < count; ++row) {
    if (!reader.next()) {
      reader.fail("expected " + std::to_string(count) + " particle lines (header 'count " + std::to_string(count) +
                  "'), found only " + std::to_string(row));
    }
    const auto& f = reader.fields();
    if (f.size() != 3 && f.size() != 5) {
      reader.fail("expected 3 columns (x y colour) or 5 (x y colour extent_x extent_y), found " +
                  std::to_string(f.size()));
    }
    if (columns == 0) {
      columns = f.size();
    } else if (f.size() != columns) {
      reader.fail("expected " + std::to_string(columns) + " columns like the first particle line, found " +
                  std::to_string(f.size()));
    }
    Detection d;
    d.x = reader.number_in_range(f[0], "x [m]", -max_abs_coordinate, max_abs_coordinate);
    d.y = reader.number_in_range(f[1], "y [m]", -max_abs_coordinate, max_abs_coordinate);
    const long color = reader.integer(f[2], "the colour class");
    if (color < 0 || color > 255) reader.fail("expected a colour class from 0 to 255");
    d.color = static_cast<int>(color);
    if (columns == 5) {
      d.extent_x = reader.number_in_range(f[3], "extent_x [m]", 0.0, max_extent);
      d.extent_y = reader.number_in_range(f[4], "extent_y [m]", 0.0, max_extent);
    }
    frame.detections.push_back(d);
  }
  frame.has_extents = columns == 5;
  reader.expect_end("after " + std::to_string(count) + " particle lines (header 'count')");
  return frame;
}

}  // namespace sorter::exchange
