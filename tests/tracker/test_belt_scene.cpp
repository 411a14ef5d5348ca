// SPDX-License-Identifier: GPL-3.0-or-later
// End to end on the synthetic belt: tracking against the line-scan baseline (docs/evaluation.md).
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "sorter/tracking/tracker.h"
#include "synthetic_belt.h"
#include "test_scene.h"

using namespace sorter::tracking;
using testing::BeltScene;
using testing::BeltSceneParameters;
using testing::box_statistics;

namespace {

struct Deviations {
  std::vector<double> tracking_time_ms, tracking_y_mm, line_scan_time_ms, line_scan_y_mm;
  long predictions = 0, matched_particles = 0, crossed_particles = 0, wrong_color = 0, duplicates = 0;
  double measurement_sigma = 0.0;  ///< the tracker's at the end [m]
};

Deviations run_scene(const BeltSceneParameters& p, TrackerParameters tracker_parameters) {
  const BeltScene scene = testing::make_belt_scene(p);
  Tracker tracker(tracker_parameters);
  Deviations out;
  std::vector<int> predictions_of_particle(scene.particles.size(), 0);
  for (const auto& frame : scene.frames) {
    for (const Prediction& prediction : tracker.process(frame).predictions) {
      ++out.predictions;
      // The evaluator's view: last_frame/last_row name the measurement, the scene knows its particle.
      const int particle = scene.particle_of_row.at(prediction.last_frame).at(prediction.last_row);
      const auto& s = scene.particles[particle];
      if (predictions_of_particle[particle]++ > 0) {
        ++out.duplicates;
        continue;
      }
      if (prediction.color != s.color) ++out.wrong_color;
      out.tracking_time_ms.push_back((s.t_bar - prediction.t_bar) * 1e3);  // actual - predicted
      out.tracking_y_mm.push_back((s.y_bar - prediction.y_bar) * 1e3);
    }
  }
  out.measurement_sigma = tracker.measurement_sigma();
  // Line scan: exact belt-end crossing, every particle at the preliminary run's mean speed.
  const double v_pr = testing::mean_end_speed(scene);
  const double last_frame_time = scene.frames.back().time;
  for (std::size_t i = 0; i < scene.particles.size(); ++i) {
    const auto& s = scene.particles[i];
    if (s.t_end > last_frame_time - 0.02) continue;  // still on the belt when the frames stop
    ++out.crossed_particles;
    if (predictions_of_particle[i] > 0) ++out.matched_particles;
    out.line_scan_time_ms.push_back((s.t_bar - (s.t_end + p.bar_x / v_pr)) * 1e3);
    out.line_scan_y_mm.push_back((s.y_bar - s.y_end) * 1e3);
  }
  return out;
}

void print(const std::string& name, const std::vector<double>& values) {
  const auto b = box_statistics(values);
  std::cout << name << ": median " << b.median << ", box [" << b.q1 << ", " << b.q3 << "], whiskers ["
            << b.whisker_low << ", " << b.whisker_high << "]\n";
}

void report(const std::string& scene, const Deviations& d) {
  print(scene + " tracking time [ms]", d.tracking_time_ms);
  print(scene + " line scan time [ms]", d.line_scan_time_ms);
  print(scene + " tracking y [mm]", d.tracking_y_mm);
  print(scene + " line scan y [mm]", d.line_scan_y_mm);
  std::cout << scene << ": " << d.predictions << " predictions for " << d.crossed_particles << " particles, "
            << d.duplicates << " duplicates, " << d.wrong_color << " wrong colour\n";
}

// part / whole as a fraction of the particles that crossed.
double share(long part, const Deviations& d) {
  return static_cast<double>(part) / static_cast<double>(d.crossed_particles);
}

}  // namespace

TEST_CASE("tracking predicts the nozzle-bar time far better than line scan", "[scene]") {
  BeltSceneParameters p;
  p.seed = 11;
  // The paper's filter: constant velocity, told the camera's noise.
  TrackerParameters cv = testing::test_scene();
  cv.motion.kind = MotionModelKind::constant_velocity;
  cv.motion.measurement.sigma = p.noise_sigma;
  cv.estimate_measurement_noise = false;
  const Deviations paper = run_scene(p, cv);
  report("base, cv", paper);
  const Deviations d = run_scene(p, testing::test_scene());
  report("base, imm (default)", d);

  for (const Deviations* run : {&paper, &d}) {
    REQUIRE(run->crossed_particles > 800);
    // Nearly every particle gets exactly one prediction, with its own colour.
    CHECK(share(run->matched_particles, *run) >= 0.97);
    CHECK(share(run->duplicates, *run) <= 0.01);
    CHECK(share(run->wrong_color, *run) <= 0.01);
    const auto tracking = box_statistics(run->tracking_time_ms);
    CHECK(tracking.iqr * 4.0 < box_statistics(run->line_scan_time_ms).iqr);
    CHECK(std::fabs(tracking.median) < 0.5);
    CHECK(box_statistics(run->tracking_y_mm).iqr * 4.0 < box_statistics(run->line_scan_y_mm).iqr);
  }
  // The paper's tracking range is about +-1.4 ms (line scan about +-8 ms), with its model.
  const auto cv_time = box_statistics(paper.tracking_time_ms);
  CHECK(cv_time.whisker_low > -1.4);
  CHECK(cv_time.whisker_high < 1.4);
  // The defaults (imm, the noise estimated) no worse than the paper's filter by more than the
  // time the camera's 0.1 mm centroid error is worth at belt speed (0.09 ms): this scene's
  // bodies relax smoothly, there is no manoeuvre for the second model to catch.
  const auto imm_time = box_statistics(d.tracking_time_ms);
  const double noise_ms = p.noise_sigma / p.belt_speed * 1e3;
  CHECK(imm_time.iqr < cv_time.iqr + noise_ms);
  // It found the camera's noise by itself. The relaxation adds a few per cent: a body landing
  // 0.3 m/s slow accelerates at 3.75 m/s^2, a dt^2 = 0.09 mm, for its first frames.
  CHECK(d.measurement_sigma == Approx(p.noise_sigma).epsilon(0.1));
  CHECK(paper.measurement_sigma == p.noise_sigma);
  CHECK(imm_time.whisker_low > cv_time.whisker_low - noise_ms);
  CHECK(imm_time.whisker_high < cv_time.whisker_high + noise_ms);
}

TEST_CASE("tracking keeps its advantage on a crowded belt with missed detections", "[scene]") {
  BeltSceneParameters p;
  p.seed = 23;
  p.duration = 1.0;
  p.arrival_rate = 2500.0;  // about 240 particles in the window at once
  p.detection_probability = 0.95;
  p.noise_sigma = 2e-4;
  const Deviations d = run_scene(p, testing::test_scene());
  report("crowded", d);
  CHECK(d.measurement_sigma == Approx(p.noise_sigma).epsilon(0.1));  // wrong associations included
  REQUIRE(d.crossed_particles > 2000);
  CHECK(share(d.matched_particles, d) >= 0.9);
  CHECK(share(d.duplicates, d) <= 0.01);
  CHECK(share(d.wrong_color, d) <= 0.02);
  CHECK(box_statistics(d.tracking_time_ms).iqr * 4.0 < box_statistics(d.line_scan_time_ms).iqr);
}
