// SPDX-License-Identifier: GPL-3.0-or-later
#include <catch2/catch.hpp>

#include "sorter/exchange/frame_file.h"
#include "sorter/exchange/text_format.h"

using namespace sorter::exchange;
using Catch::Matchers::Contains;

namespace {
// docs/protocol.md, 'Frame files', verbatim.
const char* documented_example =
    "frame 42\n"
    "time 0.210000000\n"
    "count 3\n"
    "-0.0812340 0.0101230 1\n"
    "-0.0423000 -0.0551000 0\n"
    "-0.0050120 0.0700000 0\n";

void require_error(const std::string& text, int line, const std::string& fragment) {
  try {
    parse_frame(text, "D/frame_00000042.txt");
    FAIL("no error for:\n" << text);
  } catch (const FormatError& e) {
    CHECK(e.source() == "D/frame_00000042.txt");
    CHECK(e.line() == static_cast<std::size_t>(line));
    CHECK_THAT(e.what(), Contains("D/frame_00000042.txt:" + std::to_string(line) + ":"));
    CHECK_THAT(e.what(), Contains(fragment));
  }
}
}  // namespace

TEST_CASE("frame file names follow frame_%08d.txt", "[frame]") {
  CHECK(frame_file_name(0) == "frame_00000000.txt");
  CHECK(frame_file_name(42) == "frame_00000042.txt");
  CHECK(frame_file_name(123456789) == "frame_123456789.txt");
}

TEST_CASE("the documented example frame parses to its values", "[frame]") {
  const Frame f = parse_frame(documented_example, "example");
  CHECK(f.index == 42);
  CHECK(f.time == 0.21);
  CHECK_FALSE(f.has_extents);
  REQUIRE(f.detections.size() == 3);
  CHECK(f.detections[0].x == -0.081234);
  CHECK(f.detections[0].y == 0.010123);
  CHECK(f.detections[0].color == 1);
  CHECK(f.detections[2].x == -0.005012);
  CHECK(f.detections[2].color == 0);
}

TEST_CASE("formatting writes the documented example byte for byte", "[frame]") {
  Frame f;
  f.index = 42;
  f.time = 0.21;
  f.detections = {{-0.081234, 0.010123, 1}, {-0.0423, -0.0551, 0}, {-0.005012, 0.07, 0}};
  CHECK(format_frame(f) == documented_example);
}

TEST_CASE("frames with extents round-trip and empty frames are normal", "[frame]") {
  Frame f;
  f.index = 7;
  f.time = 1.005;
  f.has_extents = true;
  f.detections = {{-0.01, 0.02, 1, 0.004, 0.0035}};
  const Frame g = parse_frame(format_frame(f), "x");
  REQUIRE(g.has_extents);
  CHECK(g.detections.at(0).extent_x == 0.004);
  CHECK(g.detections.at(0).extent_y == 0.0035);

  const Frame empty = parse_frame("frame 0\ntime 0\ncount 0\n", "x");
  CHECK(empty.detections.empty());
  CHECK(parse_frame("frame 3\ntime +1e-3\ncount 0", "x").time == 1e-3);  // no final newline
}

TEST_CASE("malformed frames name the file, the line and what was expected", "[frame][errors]") {
  require_error("", 1, "'frame <value>'");
  require_error("frame 1\ncount 0\n", 2, "'time <value>'");
  require_error("frame x\ntime 0\ncount 0\n", 1, "the frame number");
  require_error("frame -1\ntime 0\ncount 0\n", 1, ">= 0");
  require_error("frame 1\ntime nan\ncount 0\n", 2, "finite number");
  require_error("frame 1\ntime 0\ncount 2\n0 0 1\n", 5, "found only 1");
  require_error("frame 1\ntime 0\ncount 1\n0 0 1\n0.1 0 0\n", 5, "found '0.1 0 0'");
  require_error("frame 1\ntime 0\ncount 1\n0 abc 1\n", 4, "y [m]");
  require_error("frame 1\ntime 0\ncount 1\n0 inf 1\n", 4, "finite");
  require_error("frame 1\ntime 0\ncount 1\n0 0 1.5\n", 4, "colour class");
  require_error("frame 1\ntime 0\ncount 1\n0 0\n", 4, "found 2");
  require_error("frame 1\ntime 0\ncount 2\n0 0 1\n0 0 1 0.1 0.1\n", 5, "like the first particle line");
  require_error("frame 1\ntime 0\ncount 1\n0 0 1 -0.1 0.1\n", 4, "extent_x [m] (a finite number from 0 to 1e6)");
  require_error("frame 1 2\ntime 0\ncount 0\n", 1, "'frame <value>'");
}

TEST_CASE("values beyond the protocol's ranges are refused with file and line", "[frame][errors]") {
  // docs/protocol.md, 'Frame files': |x|, |y| <= 1e6 m, extents 0 to 1e6 m, |t| <= 1e10 s.
  require_error("frame 1\ntime 0\ncount 1\n-0.05 1e200 1\n", 4, "expected y [m] (a finite number from -1e6 to 1e6), found '1e200'");
  require_error("frame 1\ntime 0\ncount 1\n-1.000001e6 0 1\n", 4, "x [m] (a finite number from -1e6 to 1e6)");
  require_error("frame 1\ntime 0\ncount 1\n0 0 1 0.004 2e6\n", 4, "extent_y [m] (a finite number from 0 to 1e6)");
  require_error("frame 1\ntime 1e11\ncount 0\n", 2, "the frame time [s] (a finite number from -1e10 to 1e10)");
  require_error("frame 1\ntime 0\ncount 1\n0 -nan 1\n", 4, "y [m] (a finite number from -1e6 to 1e6)");
  const Frame edge = parse_frame("frame 1\ntime -1e10\ncount 1\n1e6 -1e6 255 1e6 0\n", "x");
  CHECK(edge.time == -1e10);
  CHECK(edge.detections.at(0).x == 1e6);
  CHECK(edge.detections.at(0).y == -1e6);
  CHECK(edge.detections.at(0).extent_x == 1e6);
}

TEST_CASE("a count the file cannot hold is refused at its line before anything is allocated", "[frame][errors]") {
  // n lines take at least 2 n - 1 bytes (a character and a newline each, the last may lack it);
  // 18 bytes follow the count here, room for at most 9 lines.
  const std::string rows = "-0.05 0.01 1\n0 0 1";
  require_error("frame 1\ntime 0\ncount 1000000000\n" + rows, 3, "'count 1000000000' needs at least 1999999999 bytes");
  require_error("frame 1\ntime 0\ncount 9223372036854775807\n" + rows, 3, "the file holds only 18 bytes after it");
  require_error("frame 1\ntime 0\ncount 10\n" + rows, 3, "needs at least 19 bytes");
  require_error("frame 1\ntime 0\ncount 9\n" + rows, 6, "found only 2");  // a count that fits is read line by line
}

TEST_CASE("a NaN is never written into a frame", "[frame][errors]") {
  Frame f;
  f.detections = {{std::nan(""), 0.0, 0}};
  CHECK_THROWS_AS(format_frame(f), std::invalid_argument);
}
