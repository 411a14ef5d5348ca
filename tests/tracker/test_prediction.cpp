// SPDX-License-Identifier: GPL-3.0-or-later
// Prediction to the nozzle bar (docs/tracker.md, 'Prediction and valves') and valve commands, by hand.
#include <cmath>
#include <limits>
#include <vector>

#include <catch2/catch.hpp>

#include "sorter/tracking/prediction.h"
#include "test_scene.h"

using namespace sorter::tracking;
using sorter::exchange::ValveCommand;

TEST_CASE("nozzle index is floor((y + 0.09) / p) clamped", "[prediction]") {
  const NozzleBar bar = testing::test_bar();
  const double p = 0.18 / 16.0;
  CHECK(bar.pitch() == Approx(0.01125));
  CHECK(bar.nozzle_at(-0.09) == 0);
  CHECK(bar.nozzle_at(-0.09 + p - 1e-9) == 0);
  CHECK(bar.nozzle_at(-0.09 + p + 1e-9) == 1);
  CHECK(bar.nozzle_at(0.0) == 8);
  CHECK(bar.nozzle_at(-0.2) == 0);
  CHECK(bar.nozzle_at(0.09) == 15);
  CHECK(bar.nozzle_at(0.5) == 15);
  CHECK(bar.nozzle_at(1e300) == 15);
  CHECK(bar.nozzle_at(-1e300) == 0);
}

TEST_CASE("nozzle_at refuses a position that is not a number instead of casting it", "[prediction]") {
  const NozzleBar bar = testing::test_bar();
  CHECK_THROWS_WITH(bar.nozzle_at(std::nan("")), Catch::Contains("nozzle_at") && Catch::Contains("nan"));
  CHECK_THROWS_AS(bar.nozzle_at(std::numeric_limits<double>::infinity()), std::invalid_argument);
  // A bar whose pitch overflows would turn every position into NaN: refused when built.
  CHECK_THROWS_AS(ValveScheduler(ValveParameters{}, NozzleBar{-1.7e308, 1.7e308, 16}), std::invalid_argument);
}

TEST_CASE("bar crossing from the last filtered state", "[prediction]") {
  const NozzleBar bar = testing::test_bar();
  const BeltFlight vertical_jets = testing::test_flight();
  // t = 0.2 + (0.075 + 0.002) / 1.1 = 0.27; y = 0.01 + 0.05 * 0.07 = 0.0135.
  const auto c = predict_bar_crossing(ExitState{0.2, -0.002, 0.01, 1.1, 0.05}, bar, vertical_jets, 0.05);
  REQUIRE(c);
  CHECK(c->t == Approx(0.27));
  CHECK(c->y == Approx(0.0135));
  CHECK(c->nozzle == 9);  // (0.0135 + 0.09) / 0.01125 = 9.2
  CHECK_FALSE(predict_bar_crossing(ExitState{0.2, -0.002, 0.01, 0.01, 0.0}, bar, vertical_jets, 0.05));
  CHECK_FALSE(predict_bar_crossing(ExitState{0.2, -0.002, 0.01, -1.0, 0.0}, bar, vertical_jets, 0.05));
  CHECK_FALSE(predict_bar_crossing(ExitState{0.2, -0.002, std::nan(""), 1.0, 0.0}, bar, vertical_jets, 0.05));
}

TEST_CASE("with tilted jets the tracker times the opening for their plane", "[prediction]") {
  // Jets along (0.6, 0.8) through the aim point (0.075, -0.0265); the body rides the belt at
  // 1.0 m/s to x = 0, leaves it at z = 0.001 and falls. Its path meets the plane after
  // s = (-b + sqrt(b^2 - 4ac)) / 2a with a = 0.6 g / 2, b = 0.8, c = -0.8 * 0.075 - 0.6 * 0.0275:
  // s = 0.0749561 s after the belt end, 0.010 s after the last measurement at x = -0.010.
  BeltFlight flight = testing::test_flight();
  flight.jets = JetPlane{0.075, -0.0265, 0.6, 0.8};
  flight.release_z = 0.001;
  const auto c = predict_bar_crossing(ExitState{0.5, -0.010, 0.02, 1.0, 0.1}, testing::test_bar(), flight, 0.05);
  REQUIRE(c);
  CHECK(c->t == Approx(0.5 + 0.010 + 0.0749561).margin(1e-7));
  CHECK(c->y == Approx(0.02 + 0.1 * (0.010 + 0.0749561)).margin(1e-8));
  // Earlier than the vertical plane x = 0.075 would say, by 0.044 mm of flight at 1 m/s.
  CHECK(c->t < 0.5 + 0.010 + 0.075);
}

TEST_CASE("valves open d/2 either side, only for the eject colour", "[prediction]") {
  const NozzleBar bar = testing::test_bar();
  const ValveScheduler valves(ValveParameters{0.005, 1, 0.0}, bar);
  std::vector<ValveCommand> out;
  valves.schedule(0, BarCrossing{0.3150, 0.0, 8}, out);
  CHECK(out.empty());
  valves.schedule(1, BarCrossing{0.3150, 0.0, 8}, out);
  REQUIRE(out.size() == 1);
  CHECK(out[0].valve == 8);
  CHECK(out[0].t_open == Approx(0.3125));
  CHECK(out[0].t_close == Approx(0.3175));
}

TEST_CASE("the neighbour valve opens near a border when asked", "[prediction]") {
  const NozzleBar bar = testing::test_bar();
  const ValveScheduler valves(ValveParameters{0.005, 1, 0.002}, bar);
  std::vector<ValveCommand> out;
  const double border = -0.09 + 8 * bar.pitch();
  valves.schedule(1, BarCrossing{0.3, border + 0.001, 8}, out);  // 1 mm right of valve 8's left border
  REQUIRE(out.size() == 2);
  CHECK(out[1].valve == 7);
  out.clear();
  valves.schedule(1, BarCrossing{0.3, border + bar.pitch() - 0.0015, 8}, out);
  REQUIRE(out.size() == 2);
  CHECK(out[1].valve == 9);
  out.clear();
  valves.schedule(1, BarCrossing{0.3, border + 0.5 * bar.pitch(), 8}, out);
  CHECK(out.size() == 1);
  out.clear();
  valves.schedule(1, BarCrossing{0.3, -0.0895, 0}, out);  // no valve left of 0
  CHECK(out.size() == 1);
}

TEST_CASE("bad valve parameters are refused", "[prediction]") {
  CHECK_THROWS_AS(ValveScheduler(ValveParameters{0.0, 1, 0.0}, testing::test_bar()), std::invalid_argument);
  CHECK_THROWS_AS(ValveScheduler(ValveParameters{0.005, 1, -1.0}, testing::test_bar()), std::invalid_argument);
  CHECK_THROWS_AS(ValveScheduler(ValveParameters{}, NozzleBar{0.09, -0.09, 16}), std::invalid_argument);
  CHECK_THROWS_AS(ValveScheduler(ValveParameters{}, NozzleBar{-0.09, 0.09, 0}), std::invalid_argument);
}
