// SPDX-License-Identifier: GPL-3.0-or-later
#include <catch2/catch.hpp>

#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>

#include "sorter/exchange/text_format.h"
#include "valve_schedule.h"

using sorter::jet::Opening;
using sorter::jet::ValveSchedule;
using Outcome = ValveSchedule::Outcome;

TEST_CASE("A valve is open from t_open up to t_close and only then", "[schedule]") {
  ValveSchedule s(16);
  CHECK(s.add({5, 0.010, 0.015}, 0.0) == Outcome::scheduled);
  CHECK_FALSE(s.is_open(5, 0.0099999));
  CHECK(s.is_open(5, 0.010));
  CHECK(s.is_open(5, 0.0149999));
  CHECK_FALSE(s.is_open(5, 0.015));
  CHECK_FALSE(s.is_open(4, 0.012));
  CHECK_FALSE(s.is_open(6, 0.012));
}

TEST_CASE("Overlapping and touching openings merge, disjoint ones stay apart", "[schedule]") {
  ValveSchedule s(16);
  s.add({2, 0.10, 0.20}, 0.0);
  s.add({2, 0.15, 0.25}, 0.0);  // overlaps
  s.add({2, 0.25, 0.30}, 0.0);  // touches
  s.add({2, 0.40, 0.50}, 0.0);  // apart
  s.add({2, 0.05, 0.06}, 0.0);  // before
  CHECK(s.is_open(2, 0.055));
  CHECK_FALSE(s.is_open(2, 0.07));
  CHECK(s.is_open(2, 0.12));
  CHECK(s.is_open(2, 0.27));
  CHECK_FALSE(s.is_open(2, 0.35));
  CHECK(s.is_open(2, 0.45));
  s.add({2, 0.0, 1.0}, 0.0);  // swallows all
  CHECK(s.is_open(2, 0.35));
  CHECK(s.scheduled() == 6);
  CHECK(s.late() == 0);
}

TEST_CASE("Late openings apply from now, expired ones are dropped and counted", "[schedule]") {
  ValveSchedule s(16);
  CHECK(s.add({1, 0.10, 0.20}, 0.15) == Outcome::late);
  CHECK_FALSE(s.is_open(1, 0.12));
  CHECK(s.is_open(1, 0.15));
  CHECK(s.add({1, 0.10, 0.15}, 0.15) == Outcome::expired);
  CHECK(s.late() == 2);
  CHECK(s.scheduled() == 2);
}

TEST_CASE("Bad openings are refused", "[schedule]") {
  ValveSchedule s(16);
  CHECK_THROWS_AS(s.add({16, 0.1, 0.2}, 0.0), std::out_of_range);
  CHECK_THROWS_WITH(s.add({-1, 0.1, 0.2}, 0.0), Catch::Contains("valve -1 does not exist (valves 0 to 15)"));
  CHECK_THROWS_AS(s.add({3, 0.2, 0.2}, 0.0), std::invalid_argument);
  CHECK_THROWS_AS(s.add({3, 0.2, 0.1}, 0.0), std::invalid_argument);
  CHECK_THROWS_AS(ValveSchedule(0), std::invalid_argument);
}

TEST_CASE("open_at flags the open valves and forgets finished intervals", "[schedule]") {
  ValveSchedule s(4);
  s.add({0, 0.0, 0.1}, 0.0);
  s.add({3, 0.05, 0.2}, 0.0);
  std::vector<unsigned char> flags;
  CHECK(s.open_at(0.06, flags) == 2);
  CHECK(flags == std::vector<unsigned char>{1, 0, 0, 1});
  CHECK(s.open_at(0.15, flags) == 1);
  CHECK(flags == std::vector<unsigned char>{0, 0, 0, 1});
  CHECK_FALSE(s.idle_after(0.15));
  CHECK(s.open_at(0.2, flags) == 0);
  CHECK(s.idle_after(0.2));
  CHECK_FALSE(s.is_open(0, 0.05));  // pruned at 0.15: only the future is kept
}

TEST_CASE("Schedule files: one opening per line, strict errors with file and line", "[schedule]") {
  const std::string path = "test_valve_schedule.tmp";
  auto write = [&](const std::string& text) { std::ofstream(path) << text; };
  write("# valve t_open t_close\n\n3 0.010 0.015\n 15  0.02 0.03 \n");
  const auto openings = sorter::jet::read_schedule(path, 16);
  REQUIRE(openings.size() == 2);
  CHECK(openings[0].valve == 3);
  CHECK(openings[0].open == 0.010);
  CHECK(openings[1].close == 0.03);

  write("3 0.01 0.02\n16 0.01 0.02\n");
  CHECK_THROWS_WITH(sorter::jet::read_schedule(path, 16), Catch::Contains(path + ":2: valve 16 does not exist"));
  write("3 0.01\n");
  CHECK_THROWS_WITH(sorter::jet::read_schedule(path, 16), Catch::Contains(path + ":1: expected 'valve t_open t_close'"));
  write("3 0.02 0.01\n");
  CHECK_THROWS_WITH(sorter::jet::read_schedule(path, 16), Catch::Contains(":1: expected the closing time after"));
  write("3 nan 0.01\n");
  CHECK_THROWS_WITH(sorter::jet::read_schedule(path, 16), Catch::Contains(":1: expected an opening time [s] (a finite number)"));
  write("x 0.0 0.01\n");
  CHECK_THROWS_AS(sorter::jet::read_schedule(path, 16), sorter::exchange::FormatError);
  std::remove(path.c_str());
  CHECK_THROWS_WITH(sorter::jet::read_schedule("no/such/schedule", 16), Catch::Contains("no/such/schedule: cannot open"));
}

TEST_CASE("A schedule restored from its openings and counts is the same schedule", "[schedule]") {
  ValveSchedule schedule(3);
  schedule.add({0, 0.10, 0.20}, 0.0);
  schedule.add({0, 0.15, 0.25}, 0.0);  // merges with the first
  schedule.add({2, 0.30, 0.35}, 0.0);
  schedule.add({1, 0.01, 0.02}, 0.05);  // expired
  const std::vector<Opening> openings = schedule.openings();
  REQUIRE(openings.size() == 2);
  CHECK(openings[0].valve == 0);
  CHECK(openings[0].open == 0.10);
  CHECK(openings[0].close == 0.25);
  CHECK(openings[1].valve == 2);

  ValveSchedule restored = ValveSchedule::restored(3, openings, schedule.scheduled(), schedule.late());
  CHECK(restored.scheduled() == 4);
  CHECK(restored.late() == 1);
  for (const double t : {0.05, 0.10, 0.2499, 0.25, 0.30, 0.34, 0.35})
    for (int valve = 0; valve < 3; ++valve) {
      CAPTURE(t, valve);
      CHECK(restored.is_open(valve, t) == schedule.is_open(valve, t));
    }
  CHECK_THROWS_AS(ValveSchedule::restored(2, openings, 4, 1), std::out_of_range);  // valve 2 of a 2-valve bar
}
