// SPDX-License-Identifier: GPL-3.0-or-later
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <stdexcept>
#include <string>

#include "jet_field.h"
#include "sorter/exchange/text_format.h"

using namespace sorter::jet;
using sorter::exchange::FormatError;

namespace {

const std::string header =
    "# test field\n"
    "format sorter-jet-field 1\n"
    "spacing 0.002\n"
    "origin -0.004 -0.002 0.000\n"
    "size 4 2 3\n";

const std::string valid = header +
                          "cells 4\n"
                          "0 0 0 1 2 3\n"
                          "3 1 2 0 0 10\n"
                          "1 1 2 4 0 0\n"
                          "1 0 1 -1 0 5\n";

// Three valves 5 mm apart along +y, blowing up (+z); the boxes (8 mm wide) overlap.
BarPlacement bar_up(Overlap overlap = Overlap::sum) {
  return {{0.075, -0.09, -0.01}, {0.0, 1.0, 0.0}, {0.0, 0.0, 1.0}, 0.005, 3, overlap};
}

JetBar make_bar(const BarPlacement& placement) {
  JetField field = JetField::parse(valid, "valid.jet");
  JetBar bar(field.geometry(), placement);
  bar.set_field(std::move(field));
  return bar;
}

void check_vec(const Vec3& got, const Vec3& expected) {
  for (int d = 0; d < 3; ++d) CHECK(got[d] == Approx(expected[d]).margin(1e-12));
}

std::string error_of(const std::string& text) {
  try {
    JetField::parse(text, "bad.jet");
  } catch (const FormatError& e) {
    return e.what();
  }
  return "no error";
}

// A 20 x 20 x 20 mm box of 2 mm cubes in which every cube blows us = k + 1 (k: its layer along
// the jet), so that each cube's share is visible in a mean.
JetField layered_field() {
  std::string text = "format sorter-jet-field 1\nspacing 0.002\norigin -0.01 -0.01 0.0\nsize 10 10 10\ncells 1000\n";
  for (int k = 0; k < 10; ++k)
    for (int j = 0; j < 10; ++j)
      for (int i = 0; i < 10; ++i) text += std::to_string(i) + " " + std::to_string(j) + " " + std::to_string(k) + " 0 0 " + std::to_string(k + 1) + "\n";
  return JetField::parse(text, "layered.jet");
}

}  // namespace

TEST_CASE("A valid field: header and cube velocities, unlisted cubes are still air", "[jetfield]") {
  const JetField f = JetField::parse(valid, "valid.jet");
  CHECK(f.geometry().spacing == 0.002);
  CHECK(f.geometry().size == std::array<int, 3>{4, 2, 3});
  CHECK(f.geometry().cells == 4);
  REQUIRE(f.at({-0.003, -0.001, 0.001}));
  check_vec(*f.at({-0.003, -0.001, 0.001}), {1, 2, 3});         // cube (0,0,0)
  check_vec(*f.at({0.0039, 0.0019, 0.0059}), {0, 0, 10});       // cube (3,1,2)
  check_vec(*f.at({-0.0015, -0.0005, 0.0035}), {-1, 0, 5});     // cube (1,0,1)
  check_vec(*f.at({0.001, 0.001, 0.001}), {0, 0, 0});           // not listed
  CHECK(f.at({0.004, 0.0, 0.001}) == nullptr);                  // upper faces are outside
  CHECK(f.at({-0.0041, 0.0, 0.001}) == nullptr);
  CHECK(f.at({0.0, 0.0, -1e-9}) == nullptr);
}

TEST_CASE("Bad field files are refused with file, line and what was expected", "[jetfield]") {
  CHECK_THAT(error_of("format sorter-jet-field 2\n"), Catch::Contains("bad.jet:1: unsupported jet field format version '2'"));
  CHECK_THAT(error_of("# c\nformat other 1\n"), Catch::Contains("bad.jet:2: expected 'format sorter-jet-field 1'"));
  CHECK_THAT(error_of("format sorter-jet-field 1\norigin 0 0 0\n"),
             Catch::Contains("bad.jet:2: expected 'spacing' followed by the cube edge [m] (header keywords in the order"));
  CHECK_THAT(error_of("format sorter-jet-field 1\nspacing -0.002\n"), Catch::Contains("bad.jet:2: expected a positive cube edge"));
  CHECK_THAT(error_of("format sorter-jet-field 1\nspacing 0.002\norigin 0 0\n"),
             Catch::Contains("bad.jet:3: expected 'origin' followed by three coordinates"));
  CHECK_THAT(error_of("format sorter-jet-field 1\nspacing 0.002\norigin 0 0 0\nsize 4 0 3\n"),
             Catch::Contains("bad.jet:4: expected cube counts between 1 and"));
  CHECK_THAT(error_of(header + "cells 25\n"), Catch::Contains("bad.jet:6: expected between 1 and 24 data lines"));
  CHECK_THAT(error_of(header + "cells 0\n"), Catch::Contains("bad.jet:6: expected between 1 and 24 data lines"));
  // A header alone may not claim a box larger than the memory the reader allows (1e7 cubes).
  CHECK_THAT(error_of("format sorter-jet-field 1\nspacing 0.002\norigin 0 0 0\nsize 1000 1000 11\ncells 1\n"),
             Catch::Contains("bad.jet:4: the box of 11000000 cubes is too large (at most 10000000)"));
  CHECK_THAT(error_of(header), Catch::Contains("expected 'cells' followed by the number of data lines, found the end of the file"));
  // Wrong counts, both ways.
  CHECK_THAT(error_of(header + "cells 2\n0 0 0 1.000 2.000 3.000\n"),
             Catch::Contains("expected 2 data lines ('cells 2'), found 1"));
  CHECK_THAT(error_of(header + "cells 1\n0 0 0 1 2 3\n1 0 0 1 2 3\n"),
             Catch::Contains("bad.jet:8: expected the end of the data after 1 data lines"));
  // Index outside the box, duplicate, non-number, NaN, Inf, wrong field count, late comment.
  CHECK_THAT(error_of(header + "cells 1\n0 2 0 1 2 3\n"),
             Catch::Contains("bad.jet:7: cube index j = 2 lies outside the box (0 to 1)"));
  CHECK_THAT(error_of(header + "cells 1\n-1 0 0 1 2 3\n"), Catch::Contains("cube index i = -1 lies outside"));
  CHECK_THAT(error_of(header + "cells 2\n0 0 0 1 2 3\n0 0 0 1 2 3\n"), Catch::Contains("bad.jet:8: cube 0 0 0 is listed twice"));
  CHECK_THAT(error_of(header + "cells 1\n0 0 0 1 x 3\n"),
             Catch::Contains("bad.jet:7: expected a velocity component [m/s] (a finite number), found 'x'"));
  CHECK_THAT(error_of(header + "cells 1\n0 0 0 1 nan 3\n"), Catch::Contains("bad.jet:7: expected a velocity component"));
  CHECK_THAT(error_of(header + "cells 1\n0 0 0 1 2 inf\n"), Catch::Contains("bad.jet:7: expected a velocity component"));
  CHECK_THAT(error_of(header + "cells 1\n0 0 0 1.0 2.0\n"),
             Catch::Contains("bad.jet:7: expected a data line 'i j k ua ub us', found 5"));
  CHECK_THAT(error_of(header + "cells 1\n# late\n0 0 0 1 2 3\n"), Catch::Contains("bad.jet:7: comment lines are allowed only before"));
  CHECK_THAT(error_of(header + "cells 1\n0.5 0 0 1 2 3\n"), Catch::Contains("expected a cube index (an integer)"));
}

TEST_CASE("A header that announces more data lines than the file can hold is refused before any allocation",
          "[jetfield]") {
  // Each data line takes at least 12 bytes ("0 0 0 0 0 0" and the line end before it).
  CHECK_THAT(error_of(header + "cells 2\n0 0 0 1 2 3\n"),
             Catch::Contains("bad.jet:6: 'cells 2' announces more data lines than the file holds: only 13 bytes "
                             "follow, room for at most 1 (a data line takes at least 12 bytes"));
  CHECK_THAT(error_of(header + "cells 1\n"), Catch::Contains("bad.jet:6: 'cells 1' announces more data lines"));
  // The shortest lines fit exactly, the last one without its line end.
  CHECK(JetField::parse(header + "cells 2\n0 0 0 0 0 0\n1 0 0 0 0 0", "short.jet").geometry().cells == 2);
  // The file: 5 million cubes announced by a header alone (the box within the reader's
  // limit). Refused from the header, so a scene refuses it when the fix is defined and never
  // allocates its box.
  const std::string huge = "format sorter-jet-field 1\nspacing 0.002\norigin 0 0 0\nsize 500 500 20\ncells 5000000\n";
  const std::string path = "test_jet_field.huge.jet";
  std::ofstream(path) << huge;
  CHECK_THROWS_WITH(JetField::read_geometry(path),
                    Catch::Contains(path + ":5: 'cells 5000000' announces more data lines than the file holds: "
                                           "only 1 bytes follow, room for at most 0"));
  std::remove(path.c_str());
}

TEST_CASE("Reading from disk: the geometry alone, the whole field, a missing file", "[jetfield]") {
  const std::string path = "test_jet_field.tmp.jet";
  std::ofstream(path) << valid;
  const FieldGeometry g = JetField::read_geometry(path);
  CHECK(g.source == path);
  CHECK(g.origin == Vec3{-0.004, -0.002, 0.0});
  CHECK(JetField::read(path).at({0.0039, 0.0019, 0.0059}) != nullptr);
  std::ofstream(path) << header << "cells 1\n9 0 0 1 2 3\n";
  CHECK_THROWS_WITH(JetField::read(path), Catch::Contains(path + ":7: cube index i = 9"));
  std::remove(path.c_str());
  CHECK_THROWS_WITH(JetField::read("no/such.jet"), Catch::Contains("no/such.jet: cannot open the jet field file"));
}

TEST_CASE("Placement: each valve's copy sits at its pitch, local velocities turn into the global frame", "[jetfield]") {
  const JetBar bar = make_bar(bar_up());
  // Valve 1's local origin is (0.075, -0.09 + 1.5 * 0.005, -0.01); local b = s x a = -x.
  const Vec3 cube_312_of_valve1{0.075 - 0.001, -0.09 + 0.0075 + 0.0031, -0.01 + 0.005};
  check_vec(bar.velocity(cube_312_of_valve1, {0, 1, 0}), {0, 0, 10});
  // There valve 2's local a is -0.0019: its cube (1,1,2) with ua = 4 (along +y); valve 0 is 8 mm off.
  check_vec(bar.velocity(cube_312_of_valve1, {1, 0, 1}), {0, 4, 0});
  // Cube (0,0,0) of valve 2 holds (ua, ub, us) = (1, 2, 3): global 1 (+y) + 2 (-x) + 3 (+z).
  const Vec3 cube_000_of_valve2{0.075 + 0.001, -0.09 + 0.0125 - 0.003, -0.01 + 0.001};
  check_vec(bar.velocity(cube_000_of_valve2, {0, 0, 1}), {-2, 1, 3});
  CHECK(bar.inside(cube_000_of_valve2));
  check_vec(bar.velocity(cube_000_of_valve2, {0, 0, 0}), {0, 0, 0});  // closed: still air
  CHECK_FALSE(bar.inside({0.075, -0.09 + 0.0125 - 0.003, -0.0101}));
  CHECK_FALSE(bar.inside({0.075, -0.07349, -0.005}));  // just past valve 2's box (ends at -0.0735)
  CHECK(bar.inside({0.075, -0.07351, -0.005}));
}

TEST_CASE("Overlapping neighbours: summed, or the larger one", "[jetfield]") {
  // A point in valve 0's cube (3,1,2) (0, 0, 10) and valve 1's cube (1,1,2) (4, 0, 0).
  const Vec3 p{0.074, -0.09 + 0.0025 + 0.003, -0.005};
  const JetBar sum = make_bar(bar_up(Overlap::sum));
  check_vec(sum.velocity(p, {1, 0, 0}), {0, 0, 10});
  check_vec(sum.velocity(p, {0, 1, 0}), {0, 4, 0});
  check_vec(sum.velocity(p, {1, 1, 0}), {0, 4, 10});
  const JetBar largest = make_bar(bar_up(Overlap::largest));
  check_vec(largest.velocity(p, {1, 1, 0}), {0, 0, 10});
  check_vec(largest.velocity(p, {0, 1, 1}), {0, 4, 0});
}

TEST_CASE("Bounds cover every valve's box, other orientations", "[jetfield]") {
  const JetBar bar = make_bar(bar_up());
  const auto& b = bar.bounds();
  check_vec(b[0], {0.073, -0.0915, -0.01});
  check_vec(b[1], {0.077, -0.0735, -0.004});
  // Blowing along +x with the bar along +y: b = x cross y = +z.
  const JetBar sideways = make_bar({{0.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, {1.0, 0.0, 0.0}, 0.005, 1, Overlap::sum});
  check_vec(sideways.velocity({0.005, 0.0025 + 0.003, 0.001}, {1}), {10, 0, 0});
  check_vec(sideways.velocity({0.001, 0.0025 - 0.003, -0.001}, {1}), {3, 1, 2});
}

TEST_CASE("Placement errors", "[jetfield]") {
  const FieldGeometry g = JetField::parse(valid, "valid.jet").geometry();
  auto placement = bar_up();
  placement.direction = {0.0, 0.6, 0.8};
  CHECK_THROWS_WITH(JetBar(g, placement), Catch::Contains("perpendicular"));
  placement = bar_up();
  placement.axis = {0.0, 2.0, 0.0};
  CHECK_THROWS_WITH(JetBar(g, placement), Catch::Contains("unit vector"));
  placement = bar_up();
  placement.pitch = 0.0;
  CHECK_THROWS_WITH(JetBar(g, placement), Catch::Contains("pitch"));
  JetBar bar(g, bar_up());
  CHECK_FALSE(bar.has_field());
  check_vec(bar.velocity({0.074, -0.0795, -0.005}, {1, 1, 1}), {0, 0, 0});
  FieldGeometry other = g;
  other.size[2] = 4;
  JetBar mismatched(other, bar_up());
  CHECK_THROWS_WITH(mismatched.set_field(JetField::parse(valid, "valid.jet")), Catch::Contains("box changed"));
}

TEST_CASE("A body sees the mean over the cubes whose centres lie inside its spheres", "[jetfield]") {
  // One valve: every cube of valve 0 blows (0, 0, us = k + 1).
  JetField field = layered_field();
  JetBar bar(field.geometry(), {{0.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, {0.0, 0.0, 1.0}, 0.02, 1, Overlap::sum});
  bar.set_field(std::move(field));
  const std::vector<unsigned char> open{1};

  // Brute force over the lattice: cube centres at (x, y, z) = (-(b), a, s) with a, b = -0.009 + 0.002 n.
  auto brute = [&](const std::vector<Sphere>& spheres, int& count) {
    double sum = 0.0;
    count = 0;
    for (int k = -3; k < 13; ++k)
      for (int j = -3; j < 13; ++j)
        for (int i = -3; i < 13; ++i) {
          const Vec3 c{-(-0.009 + 0.002 * j), 0.01 - 0.009 + 0.002 * i, 0.001 + 0.002 * k};
          bool in = false;
          for (const auto& s : spheres) {
            const double dx = c[0] - s.centre[0], dy = c[1] - s.centre[1], dz = c[2] - s.centre[2];
            in = in || dx * dx + dy * dy + dz * dz <= s.radius * s.radius;
          }
          if (!in || i < 0 || i > 9 || j < 0 || j > 9 || k < 0 || k > 9) continue;
          sum += k + 1;
          ++count;
        }
    return count ? sum / count : 0.0;
  };

  const std::vector<Sphere> pair{{{0.0003, 0.0102, 0.0051}, 0.0031}, {{0.0013, 0.0121, 0.0072}, 0.0024}};
  int expected_cells = 0;
  const double expected = brute(pair, expected_cells);
  const BodySample s = bar.sample_body(pair, {0.0008, 0.011, 0.006}, open);
  CHECK(s.in_field);
  CHECK(expected_cells > 5);
  CHECK(s.cells == expected_cells);
  check_vec(s.velocity, {0, 0, expected});

  // The same sphere twice counts each cube once.
  const std::vector<Sphere> twice{pair[0], pair[0]};
  const std::vector<Sphere> once{pair[0]};
  CHECK(bar.sample_body(twice, pair[0].centre, open).cells == bar.sample_body(once, pair[0].centre, open).cells);

  // Half outside the box (z < 0): only the cubes inside count.
  const std::vector<Sphere> low{{{0.0, 0.01, 0.0005}, 0.003}};
  const double expected_low = brute(low, expected_cells);
  const BodySample sl = bar.sample_body(low, low[0].centre, open);
  CHECK(sl.cells == expected_cells);
  check_vec(sl.velocity, {0, 0, expected_low});

  // Too small to hold a cube centre: the field at the centre of mass (cube k = 2 -> us = 3).
  const std::vector<Sphere> tiny{{{0.0, 0.0105, 0.0049}, 0.0004}};
  const BodySample st = bar.sample_body(tiny, tiny[0].centre, open);
  CHECK(st.in_field);
  CHECK(st.cells == 0);
  check_vec(st.velocity, {0, 0, 3});

  // Outside: nothing.
  const std::vector<Sphere> far{{{0.05, 0.01, 0.01}, 0.003}};
  CHECK_FALSE(bar.sample_body(far, far[0].centre, open).in_field);
  // Inside with the valve closed: still air, but in the field.
  const BodySample closed = bar.sample_body(pair, {0.0008, 0.011, 0.006}, {0});
  CHECK(closed.in_field);
  check_vec(closed.velocity, {0, 0, 0});
}

TEST_CASE("A body at a box's edge, in the gap between two valves' boxes and across it", "[jetfield][stability]") {
  // Two valves 30 mm apart along +y, boxes 20 mm wide (valve 0: y in [0.005, 0.025), valve 1:
  // [0.035, 0.055)), so a 10 mm gap of no field lies between them; every cube blows us = k + 1.
  JetField field = layered_field();
  JetBar bar(field.geometry(), {{0.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, {0.0, 0.0, 1.0}, 0.03, 2, Overlap::sum});
  bar.set_field(std::move(field));

  // Brute force over valve 0's lattice continued along the bar (cube centres at y = 0.015 +
  // (-0.009 + 0.002 n), x = -(-0.009 + 0.002 m), z = 0.001 + 0.002 k): a centre inside the
  // sphere and inside valve v's box counts, blowing k + 1 if v is open and 0 if not.
  auto brute = [](const Sphere& s, const std::vector<unsigned char>& open, int& count) {
    double sum = 0.0;
    count = 0;
    for (int n = -10; n < 40; ++n)
      for (int m = -10; m < 20; ++m)
        for (int k = -3; k < 13; ++k) {
          const Vec3 c{-(-0.009 + 0.002 * m), 0.015 - 0.009 + 0.002 * n, 0.001 + 0.002 * k};
          const double dx = c[0] - s.centre[0], dy = c[1] - s.centre[1], dz = c[2] - s.centre[2];
          if (dx * dx + dy * dy + dz * dz > s.radius * s.radius || m < 0 || m > 9 || k < 0 || k > 9) continue;
          for (int v = 0; v < 2; ++v) {
            const double a = c[1] - (0.015 + 0.03 * v);
            if (a < -0.01 || a >= 0.01) continue;
            sum += open[static_cast<std::size_t>(v)] ? k + 1 : 0;
            ++count;
          }
        }
    return count ? sum / count : 0.0;
  };
  const std::vector<unsigned char> both{1, 1}, first_only{1, 0};
  int expected_cells = 0;

  SECTION("in the gap: no cube, no field, still air, no NaN") {
    const std::vector<Sphere> gap{{{0.0, 0.030, 0.009}, 0.003}};
    const BodySample s = bar.sample_body(gap, gap[0].centre, both);
    CHECK(brute(gap[0], both, expected_cells) == 0.0);
    CHECK(expected_cells == 0);
    CHECK_FALSE(s.in_field);
    CHECK(s.cells == 0);
    check_vec(s.velocity, {0, 0, 0});
  }
  SECTION("half over valve 0's outer edge: only the cubes inside its box count") {
    const Sphere edge{{0.0003, 0.0251, 0.0093}, 0.0035};
    const BodySample s = bar.sample_body({edge}, edge.centre, both);
    const double expected = brute(edge, both, expected_cells);
    CHECK(expected_cells > 5);
    CHECK(s.cells == expected_cells);
    check_vec(s.velocity, {0, 0, expected});
  }
  SECTION("across the gap: the cubes of both boxes, a closed valve's as still air") {
    const Sphere across{{-0.0004, 0.0301, 0.0091}, 0.0065};
    for (const auto& open : {both, first_only}) {
      const BodySample s = bar.sample_body({across}, across.centre, open);
      const double expected = brute(across, open, expected_cells);
      CHECK(expected_cells > 10);
      CHECK(s.in_field);
      CHECK(s.cells == expected_cells);
      check_vec(s.velocity, {0, 0, expected});
    }
    // With valve 1 closed its cubes pull the mean down: the closed half is not ignored.
    CHECK(bar.sample_body({across}, across.centre, first_only).velocity[2] <
          bar.sample_body({across}, across.centre, both).velocity[2]);
  }
  SECTION("moved across valve 0's edge in 0.1 mm steps: every sample finite, never above the field's largest") {
    for (int step = 0; step <= 100; ++step) {
      const Sphere moving{{0.0, 0.020 + 1e-4 * step, 0.0101}, 0.003};
      const BodySample s = bar.sample_body({moving}, moving.centre, both);
      const double expected = brute(moving, both, expected_cells);
      for (double u : s.velocity) CHECK(std::isfinite(u));
      CHECK(s.velocity[2] >= 0.0);
      CHECK(s.velocity[2] <= 10.0);
      CHECK(s.cells == expected_cells);
      if (expected_cells > 0) CHECK(s.velocity[2] == Approx(expected).margin(1e-12));
    }
  }
}
