// SPDX-License-Identifier: GPL-3.0-or-later
#include "synthetic_belt.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>

namespace sorter::tracking::testing {

namespace {

// Distance covered in time s by a speed relaxing from v0 to v_inf with time constant tau.
double relaxed_distance(double s, double v0, double v_inf, double tau) {
  return v_inf * s + (v0 - v_inf) * tau * (1.0 - std::exp(-s / tau));
}

double relaxed_speed(double s, double v0, double v_inf, double tau) {
  return v_inf + (v0 - v_inf) * std::exp(-s / tau);
}

// Linear interpolation of sorted samples at fraction f (the "type 7" quantile).
double quantile(const std::vector<double>& sorted, double f) {
  const double h = f * static_cast<double>(sorted.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

}  // namespace

double SceneParticle::x_at(double t, const BeltSceneParameters& p) const {
  return p.start_x + relaxed_distance(t - t_land, vx0, vx_terminal, p.relaxation_time);
}

double SceneParticle::y_at(double t, const BeltSceneParameters& p) const {
  return y_land + relaxed_distance(t - t_land, vy0, vy_terminal, p.lateral_relaxation_time);
}

BeltScene make_belt_scene(const BeltSceneParameters& p) {
  std::mt19937_64 rng(p.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  BeltScene scene;

  // Poisson arrivals.
  for (double t = 0.0;;) {
    t += -std::log(1.0 - unit(rng)) / p.arrival_rate;
    if (t > p.duration) break;
    SceneParticle s;
    s.t_land = t;
    s.y_land = (2.0 * unit(rng) - 1.0) * p.half_width;
    s.vx0 = p.entry_speed_min + (p.entry_speed_max - p.entry_speed_min) * unit(rng);
    s.vy0 = p.lateral_speed_sigma * normal(rng);
    s.vx_terminal = p.belt_speed * (1.0 - p.slip_max * unit(rng));
    s.vy_terminal = p.lateral_drift_sigma * normal(rng);
    s.color = unit(rng) < p.red_fraction ? 1 : 0;
    // Belt end: x(t) = 0 by bisection (x is increasing in t).
    double lo = 0.0, hi = 10.0;
    for (int k = 0; k < 200; ++k) {
      const double mid = 0.5 * (lo + hi);
      (s.x_at(t + mid, p) < 0.0 ? lo : hi) = mid;
    }
    const double s_end = 0.5 * (lo + hi);
    s.t_end = t + s_end;
    s.y_end = s.y_at(s.t_end, p);
    s.vx_end = relaxed_speed(s_end, s.vx0, s.vx_terminal, p.relaxation_time);
    s.vy_end = relaxed_speed(s_end, s.vy0, s.vy_terminal, p.lateral_relaxation_time);
    const double flight = p.bar_x / s.vx_end;
    s.t_bar = s.t_end + flight;
    s.y_bar = s.y_end + s.vy_end * flight;
    scene.particles.push_back(s);
  }

  const double last_time = p.duration + 0.5;
  for (long k = 0;; ++k) {
    const double t = static_cast<double>(k) / p.frame_rate;
    if (t > last_time) break;
    exchange::Frame frame;
    frame.index = k;
    frame.time = t;
    std::vector<int> members;
    for (int i = 0; i < static_cast<int>(scene.particles.size()); ++i) {
      const SceneParticle& s = scene.particles[i];
      if (t < s.t_land || t >= s.t_end) continue;
      const double x = s.x_at(t, p);
      if (x < -p.window_length || x > 0.0) continue;
      if (unit(rng) > p.detection_probability) continue;
      members.push_back(i);
    }
    std::shuffle(members.begin(), members.end(), rng);  // frames carry no order and no ids
    for (int i : members) {
      const SceneParticle& s = scene.particles[i];
      exchange::Detection d;
      d.x = s.x_at(t, p) + p.noise_sigma * normal(rng);
      d.y = s.y_at(t, p) + p.noise_sigma * normal(rng);
      d.color = s.color;
      frame.detections.push_back(d);
    }
    scene.frames.push_back(std::move(frame));
    scene.particle_of_row.push_back(std::move(members));
  }
  return scene;
}

double mean_end_speed(const BeltScene& scene) {
  if (scene.particles.empty()) throw std::invalid_argument("empty scene");
  double sum = 0.0;
  for (const SceneParticle& s : scene.particles) sum += s.vx_end;
  return sum / static_cast<double>(scene.particles.size());
}

BoxStatistics box_statistics(std::vector<double> values) {
  if (values.empty()) throw std::invalid_argument("box statistics of nothing");
  std::sort(values.begin(), values.end());
  BoxStatistics b;
  b.median = quantile(values, 0.5);
  b.q1 = quantile(values, 0.25);
  b.q3 = quantile(values, 0.75);
  b.iqr = b.q3 - b.q1;
  b.whisker_low = *std::lower_bound(values.begin(), values.end(), b.q1 - 1.5 * b.iqr);
  b.whisker_high = *(std::upper_bound(values.begin(), values.end(), b.q3 + 1.5 * b.iqr) - 1);
  return b;
}

}  // namespace sorter::tracking::testing
