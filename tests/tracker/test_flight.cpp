// SPDX-License-Identifier: GPL-3.0-or-later
// The flight from the belt end to the jets' plane, against hand-computed crossings and against a
// brute-force march along the path.
#include <cmath>
#include <limits>
#include <stdexcept>

#include <catch2/catch.hpp>

#include "sorter/tracking/flight.h"

using namespace sorter::tracking;

namespace {

constexpr double kG = 9.81;

// The first s in [0, s_max] at which the ballistic path is beyond the plane, by bisection on a
// fine march: independent of the closed form.
double brute_force_crossing(const FlightState& p, const JetPlane& plane, double s_max) {
  const auto beyond = [&](double s) {
    return plane.signed_distance(p.x + p.vx * s, p.z + p.vz * s - 0.5 * kG * s * s) > 0.0;
  };
  const int steps = 200000;
  double lo = 0.0;
  for (int k = 1; k <= steps; ++k) {
    const double s = s_max * k / steps;
    if (beyond(s) && !beyond(lo)) {
      double hi = s;
      for (int i = 0; i < 60; ++i) (beyond(0.5 * (lo + hi)) ? hi : lo) = 0.5 * (lo + hi);
      return 0.5 * (lo + hi);
    }
    lo = s;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

TEST_CASE("vertical jets: the paper's constant-velocity flight to x = bar, whatever the height", "[flight]") {
  const JetPlane vertical{0.075, -0.03, 0.0, 1.0};
  const auto at = meet_jet_plane(FlightState{1.0, 0.0, 0.01, 0.002, 1.2, -0.1, 0.3}, vertical, kG);
  REQUIRE(at);
  CHECK(at->t == Approx(1.0 + 0.075 / 1.2).epsilon(1e-14));
  CHECK(at->x == Approx(0.075).epsilon(1e-14));
  CHECK(at->y == Approx(0.01 - 0.1 * 0.075 / 1.2).epsilon(1e-14));
  const double s = 0.075 / 1.2;
  CHECK(at->z == Approx(0.002 + 0.3 * s - 0.5 * kG * s * s).epsilon(1e-13));
  CHECK(at->vz == Approx(0.3 - kG * s).epsilon(1e-13));
}

TEST_CASE("tilted jets: the crossing computed by hand and by a brute-force march", "[flight]") {
  // Jets along (0.6, 0.8) through (0.075, -0.0265); a = 0.6 g / 2 = 2.943, b = 0.8 vx - 0.6 vz,
  // c = 0.8 (0 - 0.075) - 0.6 (0.001 + 0.0265) = -0.0765. With vx = 1, vz = 0:
  // s = (-0.8 + sqrt(0.64 + 4 * 2.943 * 0.0765)) / (2 * 2.943) = 0.0749562 s.
  const JetPlane tilted{0.075, -0.0265, 0.6, 0.8};
  const FlightState start{0.0, 0.0, 0.0, 0.001, 1.0, 0.0, 0.0};
  const auto at = meet_jet_plane(start, tilted, kG);
  REQUIRE(at);
  CHECK(at->t == Approx(0.0749562).margin(1e-7));
  CHECK(tilted.signed_distance(at->x, at->z) == Approx(0.0).margin(1e-15));

  // A body higher or faster than the mean path meets the jets later in x; one that leaves the
  // belt bouncing upwards later still. Each against the march.
  for (const FlightState& p : {FlightState{0.0, 0.0, 0.0, 0.010, 1.0, 0.05, 0.0},
                               FlightState{0.0, 0.0, 0.0, 0.001, 1.3, 0.0, 0.0},
                               FlightState{0.0, 0.0, 0.0, 0.002, 0.9, 0.0, 0.25},
                               FlightState{0.0, 0.0, 0.0, 0.002, 0.7, 0.0, -0.2}}) {
    const auto c = meet_jet_plane(p, tilted, kG);
    REQUIRE(c);
    CHECK(c->t == Approx(brute_force_crossing(p, tilted, 0.5)).margin(1e-9));
  }
  const auto high = meet_jet_plane(FlightState{0.0, 0.0, 0.0, 0.011, 1.0, 0.0, 0.0}, tilted, kG);
  REQUIRE(high);
  // 10 mm higher at the same speed: about 0.49 mm of x per mm of height at this slope, so later.
  CHECK(high->x - at->x == Approx(0.0049).margin(0.0004));
}

TEST_CASE("nearly vertical jets lose no digits", "[flight]") {
  const FlightState start{0.0, 0.0, 0.0, 0.001, 1.1, 0.0, 0.0};
  const auto vertical = meet_jet_plane(start, JetPlane{0.075, -0.02, 0.0, 1.0}, kG);
  const auto nearly = meet_jet_plane(start, JetPlane{0.075, -0.02, 1e-13, 1.0}, kG);
  REQUIRE(vertical);
  REQUIRE(nearly);
  CHECK(nearly->t == Approx(vertical->t).epsilon(1e-11));
}

TEST_CASE("paths that never meet the plane, and bad input, give nothing", "[flight]") {
  // Jets tilted backwards (against the flow): a slow body thrown up never reaches them.
  const JetPlane backwards{0.075, 0.0, -0.8, 0.6};
  CHECK_FALSE(meet_jet_plane(FlightState{0.0, 0.0, 0.0, 0.0, 0.1, 0.0, 0.0}, backwards, kG));
  const JetPlane vertical{0.075, 0.0, 0.0, 1.0};
  CHECK_FALSE(meet_jet_plane(FlightState{0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0}, vertical, kG));
  CHECK_FALSE(meet_jet_plane(FlightState{0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0}, vertical, kG));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  CHECK_FALSE(meet_jet_plane(FlightState{0.0, nan, 0.0, 0.0, 1.0, 0.0, 0.0}, vertical, kG));
  CHECK_FALSE(meet_jet_plane(FlightState{0.0, 0.0, 0.0, 0.0, inf, 0.0, 0.0}, vertical, kG));
  CHECK_FALSE(meet_jet_plane(FlightState{0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0}, vertical, nan));
  // A start so far upstream that the crossing time overflows.
  CHECK_FALSE(meet_jet_plane(FlightState{0.0, -1e308, 0.0, 0.0, 1e-308, 0.0, 0.0}, vertical, kG));
}

TEST_CASE("a camera's view: ride the belt to its end, then fall from the release height", "[flight]") {
  BeltFlight flight;
  flight.belt_end_x = 0.0;
  flight.jets = JetPlane{0.075, -0.0265, 0.6, 0.8};
  flight.release_z = 0.001;
  // Seen 10 mm before the belt end at 1 m/s: it leaves the belt 10 ms later, then as above.
  const auto at = flight.meet_jets(0.2, -0.010, 0.0, 1.0, 0.0);
  REQUIRE(at);
  CHECK(at->t == Approx(0.2 + 0.010 + 0.0749562).margin(1e-7));
  CHECK_FALSE(flight.meet_jets(0.2, -0.010, 0.0, 0.0, 0.0));
  CHECK_FALSE(flight.meet_jets(0.2, -0.010, 0.0, -0.5, 0.0));
  CHECK_FALSE(flight.meet_jets(0.2, std::numeric_limits<double>::quiet_NaN(), 0.0, 1.0, 0.0));

  flight.gravity = -1.0;
  CHECK_THROWS_AS(flight.validate(), std::invalid_argument);
  flight.gravity = kG;
  flight.jets.dir_z = -0.8;  // blowing downwards
  CHECK_THROWS_AS(flight.validate(), std::invalid_argument);
  flight.jets.dir_z = 0.8;
  flight.release_z = std::numeric_limits<double>::infinity();
  CHECK_THROWS_AS(flight.validate(), std::invalid_argument);
}
