// SPDX-License-Identifier: GPL-3.0-or-later
// The camera's measurement noise, estimated online from the tracks' successive measurements.
#pragma once

#include <cstddef>
#include <vector>

#include "sorter/tracking/kalman_filter.h"

namespace sorter::tracking {

struct MeasurementNoiseParameters {
  double prior_sigma = 3e-4;  ///< used until min_samples have been seen [m]
  double floor_sigma = 1e-6;  ///< the estimate never goes below this [m]
  int window = 4000;          ///< most recent samples the estimate is taken over
  int min_samples = 200;      ///< samples before the estimate replaces the prior
  int refresh_every = 256;    ///< new samples before refresh() recomputes the estimate, at least
  double refresh_share = 0.25;  ///< and at least this share of the samples in the window
};

/// One measured centre of a track and its time.
struct TimedPosition {
  double t = 0.0;
  Position z = Position::Zero();
};

/// Estimates the standard deviation sigma of a measured centre per axis from three successive
/// measurements of one track at t1 < t2 < t3. With r = (t3 - t2) / (t2 - t1), the difference
/// e = (z3 - z2) - r (z2 - z1) removes the track's position and velocity exactly, so for a body
/// moving at constant velocity it holds measurement noise alone, of variance
/// sigma^2 (1 + (1 + r)^2 + r^2) (6 sigma^2 at equal spacing: von Neumann's successive
/// differences). What a body's acceleration adds, r a dt^2 or so, is counted as noise too: the
/// estimate is the noise the constant-velocity filter has to live with, not only the camera's.
/// The scale is robust (median of |e| over sqrt(c), divided by 0.6745, the normal's median
/// absolute deviation), so wrong associations and bounces, rare among the samples, do not move
/// it. x and y are pooled: the measurement model is isotropic (PositionMeasurementModel).
class MeasurementNoiseEstimator {
public:
  /// Throws std::invalid_argument on a non-positive or non-finite sigma, or counts < 1.
  explicit MeasurementNoiseEstimator(MeasurementNoiseParameters parameters);

  const MeasurementNoiseParameters& parameters() const noexcept { return parameters_; }

  /// Adds the samples of one triple of measurements (two: x and y). Triples with
  /// non-increasing times, or with a spacing ratio beyond 100 (a gap that makes the
  /// difference all velocity error), are skipped. Returns whether the triple was used.
  bool add(const TimedPosition& first, const TimedPosition& second, const TimedPosition& third);
  /// Recomputes the estimate once min_samples have been seen and, since the last time, both
  /// refresh_every new ones and refresh_share of the window's (a median over the window: called
  /// once per frame, not per sample). The share bounds the cost per sample however crowded the
  /// frames are (a median of n samples every n/4 new ones), while a young window, whose
  /// estimate moves most, is refreshed often. Returns true when the estimate changed.
  bool refresh();

  /// The current estimate [m]: the prior until min_samples samples, then the robust scale of
  /// the last `window` samples, never below floor_sigma.
  double sigma() const noexcept { return sigma_; }
  /// Samples seen so far (those in the window and those that left it).
  long samples() const noexcept { return samples_; }

private:
  void push(double normalised);

  MeasurementNoiseParameters parameters_;
  std::vector<double> recent_;  ///< |e| / sqrt(c), ring buffer of `window`
  std::vector<double> scratch_;
  std::size_t next_ = 0;
  std::size_t filled_ = 0;
  long samples_ = 0;
  long since_refresh_ = 0;
  double sigma_;
};

}  // namespace sorter::tracking
