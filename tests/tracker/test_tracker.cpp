// SPDX-License-Identifier: GPL-3.0-or-later
// The tracker as a whole on small hand-made scenes: crossing targets, empty and crowded frames.
#include <cmath>
#include <random>
#include <vector>

#include <catch2/catch.hpp>

#include "sorter/tracking/tracker.h"
#include "test_scene.h"

using namespace sorter::tracking;
using sorter::exchange::Detection;
using sorter::exchange::Frame;

namespace {

Frame frame_at(long k, double t, std::vector<Detection> detections) {
  Frame f;
  f.index = k;
  f.time = t;
  f.detections = std::move(detections);
  return f;
}

}  // namespace

TEST_CASE("crossing targets keep their identities", "[tracker]") {
  // Two particles cross in an X at 200 Hz: red from y = -8 mm moving +0.2 m/s, blue from
  // +8 mm moving -0.2 m/s; their centres come within 0.5 mm near x = -0.05. After the
  // crossing each track must still carry its own colour and predict its own side.
  Tracker tracker{testing::test_scene()};
  const double dt = 0.005, x0 = -0.094, v = 1.1, vy = 0.2, y0 = 0.008;
  std::vector<Prediction> predictions;
  for (long k = 0; k < 30; ++k) {
    const double t = static_cast<double>(k) * dt;
    std::vector<Detection> detections;
    const double x = x0 + v * t;
    if (x <= 0.0) {
      Detection red{x, -y0 + vy * t, 1};
      Detection blue{x + 0.0005, y0 - vy * t, 0};
      // Alternate the order so the row position carries no identity.
      if (k % 2) std::swap(red, blue);
      detections = {red, blue};
    }
    for (const Prediction& p : tracker.process(frame_at(k, t, detections)).predictions) predictions.push_back(p);
  }
  REQUIRE(predictions.size() == 2);
  for (const Prediction& p : predictions) {
    const double t_cross = (0.075 - x0 - (p.color == 0 ? 0.0005 : 0.0)) / v;
    const double y_true = p.color == 1 ? -y0 + vy * t_cross : y0 - vy * t_cross;
    CHECK(p.t_bar == Approx(t_cross).margin(2e-4));
    CHECK(p.y_bar == Approx(y_true).margin(1e-3));
    CHECK(p.vy == Approx(p.color == 1 ? vy : -vy).margin(0.01));
  }
}

TEST_CASE("empty frames and a frame crowded with particles are normal", "[tracker]") {
  Tracker tracker{testing::test_scene()};
  CHECK(tracker.process(frame_at(0, 0.0, {})).predictions.empty());
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> x(-0.1, 0.0), y(-0.09, 0.09);
  std::vector<Detection> crowd(5000);
  for (Detection& d : crowd) d = Detection{x(rng), y(rng), 0};
  tracker.process(frame_at(1, 0.005, crowd));
  CHECK(tracker.tracks().size() == 5000);
  const FrameResult& next = tracker.process(frame_at(2, 0.010, {}));
  CHECK(next.predictions.empty());  // tentative tracks never predict
  CHECK(tracker.tracks().empty());
}

TEST_CASE("time must advance, and a refused frame leaves the tracker unchanged", "[tracker]") {
  Tracker tracker{testing::test_scene()};
  tracker.process(frame_at(0, 0.100, {Detection{-0.05, 0.0, 1}}));
  CHECK_THROWS_WITH(tracker.process(frame_at(1, 0.100, {})), Catch::Contains("expected a time after"));
  CHECK_THROWS_AS(tracker.process(frame_at(1, 0.095, {})), std::invalid_argument);
  CHECK(tracker.tracks().size() == 1);
  tracker.process(frame_at(1, 0.105, {Detection{-0.0445, 0.0, 1}}));
  CHECK(tracker.tracks().size() == 1);
  CHECK(tracker.tracks()[0].hits == 2);
}

TEST_CASE("a detection beyond a camera's range is refused naming its row, the tracker unchanged", "[tracker]") {
  Tracker tracker{testing::test_scene()};
  tracker.process(frame_at(0, 0.100, {Detection{-0.05, 0.0, 1}}));
  try {
    tracker.process(frame_at(1, 0.105, {Detection{-0.0445, 0.0, 1}, Detection{-0.02, 1e200, 0}}));
    FAIL("a detection at y = 1e200 was accepted");
  } catch (const RefusedFrame& refused) {
    CHECK(refused.row() == 1);
    CHECK_THAT(refused.what(), Catch::Contains("detection 1") && Catch::Contains("from -1e6 to 1e6"));
  }
  CHECK_THROWS_AS(tracker.process(frame_at(1, 0.105, {Detection{std::nan(""), 0.0, 1}})), RefusedFrame);
  try {
    tracker.process(frame_at(1, 0.100, {}));
    FAIL("a time that does not advance was accepted");
  } catch (const RefusedFrame& refused) {
    CHECK(refused.row() == RefusedFrame::time_row);
  }
  REQUIRE(tracker.tracks().size() == 1);
  CHECK(tracker.tracks()[0].hits == 1);
  tracker.process(frame_at(1, 0.105, {Detection{-0.0445, 0.0, 1}}));
  CHECK(tracker.tracks()[0].hits == 2);
}

TEST_CASE("coincident detections are one body: one track, work bounded like a spread frame", "[tracker]") {
  // 1000 detections at one point, moving along the belt. Before they were merged, every track
  // gated every detection (10^6 pairs per frame, one cluster of 2000 taking ~2 s).
  Tracker tracker{testing::test_scene()};
  for (long k = 0; k < 5; ++k) {
    const double t = 0.005 * static_cast<double>(k);
    const FrameResult& result =
        tracker.process(frame_at(k, t, std::vector<Detection>(1000, Detection{-0.08 + 1.1 * t, 0.01, 1})));
    INFO("frame " << k);
    CHECK(result.merged_detections == 999);
    REQUIRE(tracker.tracks().size() == 1);
    CHECK(tracker.association().gated_pairs() <= 1);
    CHECK(tracker.association().largest_cluster() <= 2);
  }
  CHECK(tracker.tracks()[0].hits == 5);
  CHECK(tracker.tracks()[0].confirmed);
  CHECK(tracker.tracks()[0].last_row == 0);  // the first of the coincident rows

  // Two bodies far apart, each seen twice in shuffled rows: two tracks, each on its own row.
  Tracker pair{testing::test_scene()};
  pair.process(frame_at(0, 0.0, {Detection{-0.05, 0.02, 0}, Detection{-0.08, -0.01, 1}, Detection{-0.05, 0.02, 0},
                                 Detection{-0.08, -0.01, 1}}));
  REQUIRE(pair.tracks().size() == 2);
  CHECK(pair.tracks()[0].last_row == 0);
  CHECK(pair.tracks()[1].last_row == 1);
}
