// SPDX-License-Identifier: GPL-3.0-or-later
// Coincident detections (docs/tracker.md, 'Numerical stability'): which are kept, and the work.
#include <algorithm>
#include <random>
#include <vector>

#include <catch2/catch.hpp>

#include "sorter/tracking/coincidence.h"

using namespace sorter::tracking;

TEST_CASE("identical detections keep only their first row", "[coincidence]") {
  CoincidenceMerger merger(1e-5);
  const std::vector<Position> same(1000, Position(-0.08, 0.01));
  CHECK(merger.keep(same) == std::vector<int>{0});
  CHECK(merger.comparisons() <= 1000);  // one look back per detection, not one per pair
  CHECK(merger.keep({}).empty());
}

TEST_CASE("only detections within the distance of a kept one merge", "[coincidence]") {
  const double d = 1e-5;
  CoincidenceMerger merger(d);
  // Row 1 lies 0.8 d from row 0 and merges; row 2 lies 0.8 d from row 1 but 1.6 d from row 0,
  // the only kept one near it, and stays; row 3 lies beyond d along y only.
  const std::vector<Position> positions = {Position(0.0, 0.0), Position(0.8 * d, 0.0), Position(1.6 * d, 0.0),
                                           Position(0.0, 1.01 * d)};
  CHECK(merger.keep(positions) == std::vector<int>{0, 2, 3});
  // Kept rows come in row order whatever the order by x.
  CHECK(merger.keep({Position(0.5, 0.0), Position(-0.5, 0.0), Position(-0.5, 0.0)}) == std::vector<int>{0, 1});
}

TEST_CASE("spread detections are all kept, and the result does not depend on the row order", "[coincidence]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> x(-0.1, 0.0), y(-0.09, 0.09);
  std::vector<Position> positions(2000);
  for (Position& p : positions) p << x(rng), y(rng);
  CoincidenceMerger merger(3e-7);  // the tracker's default: a thousandth of 0.3 mm
  CHECK(merger.keep(positions).size() == positions.size());

  // Three bodies, each seen four times, rows shuffled: three kept, each at its body's position.
  std::vector<Position> repeated;
  for (int copy = 0; copy < 4; ++copy) {
    for (const Position& body : {Position(-0.05, 0.0), Position(-0.04, 0.01), Position(-0.05, 0.02)}) {
      repeated.push_back(body);
    }
  }
  std::shuffle(repeated.begin(), repeated.end(), rng);
  std::vector<Position> kept;
  for (int row : merger.keep(repeated)) kept.push_back(repeated[row]);
  const auto by_x_then_y = [](const Position& a, const Position& b) {
    return a.x() != b.x() ? a.x() < b.x() : a.y() < b.y();
  };
  std::sort(kept.begin(), kept.end(), by_x_then_y);
  CHECK(kept == std::vector<Position>{Position(-0.05, 0.0), Position(-0.05, 0.02), Position(-0.04, 0.01)});
}

TEST_CASE("a merge distance that is not a finite number >= 0 is refused", "[coincidence]") {
  CHECK_THROWS_AS(CoincidenceMerger(-1.0), std::invalid_argument);
  CHECK_THROWS_AS(CoincidenceMerger(std::nan("")), std::invalid_argument);
}
