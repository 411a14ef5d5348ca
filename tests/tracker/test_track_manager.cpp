// SPDX-License-Identifier: GPL-3.0-or-later
// Track management: birth, confirmation, misses, deletion, exit, colour vote, speed guess.
#include <vector>

#include <catch2/catch.hpp>

#include "sorter/tracking/track_manager.h"

using namespace sorter::tracking;

namespace {

const MotionFilter& filter() {
  static const ConstantVelocityFilter instance(ConstantVelocityModel{}, PositionMeasurementModel{});
  return instance;
}

// Feeds one frame: each measurement is assigned to the track listed for it (-1: none); the
// measurements are the frame's rows in order.
void step(TrackManager& manager, long frame, double time, std::vector<Measurement> measurements,
          const std::vector<int>& track_of_measurement, std::vector<Track>& exited) {
  for (std::size_t m = 0; m < measurements.size(); ++m) measurements[m].row = static_cast<int>(m);
  manager.predict(time);
  std::vector<int> measurement_of_track(manager.tracks().size(), -1);
  for (std::size_t m = 0; m < measurements.size(); ++m) {
    if (track_of_measurement[m] >= 0) measurement_of_track[track_of_measurement[m]] = static_cast<int>(m);
  }
  manager.apply(frame, time, measurements, measurement_of_track, track_of_measurement, exited);
}

Measurement at(double x, double y, int color = 0) { return {Position(x, y), color}; }

// The tests' window ends at the belt end, x = 0; new tracks start at 1.1 m/s.
TrackManagementParameters window_at_belt_end(int confirm_hits) {
  TrackManagementParameters p;
  p.window_x_max = 0.0;
  p.belt_speed = 1.1;
  p.confirm_hits = confirm_hits;
  return p;
}

}  // namespace

TEST_CASE("a track is born tentative, confirmed after the hits, and keeps its last measurement", "[tracks]") {
  TrackManagementParameters p = window_at_belt_end(3);
  TrackManager manager(p, filter());
  std::vector<Track> exited;
  step(manager, 0, 0.000, {at(-0.05, 0.01, 1)}, {-1}, exited);
  REQUIRE(manager.tracks().size() == 1);
  const Track& born = manager.tracks()[0];
  CHECK_FALSE(born.confirmed);
  CHECK(born.state.estimate.mean(1) == Approx(1.1));  // the belt-speed guess
  CHECK(born.state.estimate.mean(3) == 0.0);
  CHECK(born.state.estimate.covariance(1, 1) == Approx(0.3 * 0.3));

  step(manager, 1, 0.005, {at(-0.0445, 0.01, 1), at(-0.09, 0.0)}, {0, -1}, exited);
  REQUIRE(manager.tracks().size() == 2);
  CHECK_FALSE(manager.tracks()[0].confirmed);
  step(manager, 2, 0.010, {at(-0.085, 0.0), at(-0.039, 0.01, 0)}, {1, 0}, exited);
  const Track& first = manager.tracks()[0];
  CHECK(first.confirmed);
  CHECK(first.hits == 3);
  CHECK(first.last_frame == 2);
  CHECK(first.last_row == 1);
  CHECK(first.last_time == 0.010);
  CHECK(first.majority_color() == 1);  // two red votes against one blue
  CHECK(exited.empty());
}

TEST_CASE("tentative tracks die on the first miss, confirmed ones after max misses", "[tracks]") {
  TrackManagementParameters p = window_at_belt_end(2);
  p.max_misses = 2;
  TrackManager manager(p, filter());
  std::vector<Track> exited;
  step(manager, 0, 0.000, {at(-0.09, 0.0), at(-0.09, 0.05)}, {-1, -1}, exited);
  step(manager, 1, 0.005, {at(-0.0845, 0.0)}, {0}, exited);  // track 1 missed while tentative
  REQUIRE(manager.tracks().size() == 1);
  CHECK(manager.tracks()[0].confirmed);
  step(manager, 2, 0.010, {}, {}, exited);
  step(manager, 3, 0.015, {}, {}, exited);
  REQUIRE(manager.tracks().size() == 1);
  CHECK(manager.tracks()[0].consecutive_misses == 2);
  step(manager, 4, 0.020, {}, {}, exited);
  CHECK(manager.tracks().empty());
  CHECK(exited.empty());  // lost inside the window: no prediction
}

TEST_CASE("a missed track predicted beyond the window edge exits with its last filtered state", "[tracks]") {
  TrackManagementParameters p = window_at_belt_end(2);
  p.speed_history = 3;
  TrackManager manager(p, filter());
  std::vector<Track> exited;
  step(manager, 0, 0.000, {at(-0.008, 0.02, 1)}, {-1}, exited);
  step(manager, 1, 0.005, {at(-0.0025, 0.02, 1)}, {0}, exited);
  const State last = manager.tracks()[0].state.estimate.mean;
  step(manager, 2, 0.010, {}, {}, exited);  // predicted at x = +0.003: it has left
  CHECK(manager.tracks().empty());
  REQUIRE(exited.size() == 1);
  CHECK(exited[0].state.estimate.mean == last);
  CHECK(exited[0].last_time == 0.005);
  CHECK(exited[0].last_frame == 1);
  // The exit's vx is the new speed guess (median of one).
  CHECK(manager.speed_guess() == Approx(last(1)));
}

TEST_CASE("a track keeps its last three measurements, oldest first, skipping missed frames", "[tracks]") {
  TrackManagementParameters p = window_at_belt_end(2);
  TrackManager manager(p, filter());
  std::vector<Track> exited;
  step(manager, 0, 0.000, {at(-0.090, 0.01)}, {-1}, exited);
  step(manager, 1, 0.005, {at(-0.0845, 0.01)}, {0}, exited);
  step(manager, 2, 0.010, {}, {}, exited);  // missed: nothing remembered
  step(manager, 3, 0.015, {at(-0.0735, 0.01)}, {0}, exited);
  step(manager, 4, 0.020, {at(-0.0680, 0.01)}, {0}, exited);
  REQUIRE(manager.tracks().size() == 1);
  const Track& track = manager.tracks()[0];
  CHECK(track.hits == 4);
  CHECK(track.recent[0].t == 0.005);
  CHECK(track.recent[0].z.x() == -0.0845);
  CHECK(track.recent[1].t == 0.015);
  CHECK(track.recent[1].z.x() == -0.0735);
  CHECK(track.recent[2].t == 0.020);
  CHECK(track.recent[2].z.x() == -0.0680);
  CHECK(track.recent[2].z.y() == 0.01);
}

TEST_CASE("the speed guess is the median of recent exits", "[tracks]") {
  BeltSpeedEstimate estimate(1.1, 3);
  CHECK(estimate.guess() == 1.1);
  estimate.add(0.9);
  estimate.add(1.0);
  estimate.add(5.0);  // an outlier does not move a median of three far
  CHECK(estimate.guess() == 1.0);
  estimate.add(0.8);  // replaces 0.9: {0.8, 1.0, 5.0}
  CHECK(estimate.guess() == 1.0);
  estimate.add(0.7);  // replaces 1.0: {0.8, 0.7, 5.0}
  CHECK(estimate.guess() == 0.8);
}

TEST_CASE("colour majority breaks ties towards the smaller class", "[tracks]") {
  Track t;
  t.vote(1);
  t.vote(0);
  CHECK(t.majority_color() == 0);
  t.vote(1);
  CHECK(t.majority_color() == 1);
  t.vote(7);
  t.vote(7);
  t.vote(7);
  CHECK(t.majority_color() == 7);
}
