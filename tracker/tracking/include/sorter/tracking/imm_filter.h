// SPDX-License-Identifier: GPL-3.0-or-later
// Interacting multiple model (Blom and Bar-Shalom 1988) of two constant-velocity models: one for
// steady motion, one for manoeuvres (a body bouncing, rolling or settling on the belt).
#pragma once

#include <Eigen/Core>

#include "sorter/tracking/kalman_filter.h"
#include "sorter/tracking/motion_filter.h"

namespace sorter::tracking {

/// Mode 0 is steady (the given constant-velocity model), mode 1 manoeuvring (the same state
/// and measurement, white-noise acceleration of the manoeuvre's density). The mode is a Markov
/// chain in continuous time: a steady body starts a manoeuvre at the rate 1 / quiet_time, a
/// manoeuvre ends at the rate 1 / manoeuvre_time, so the switching probabilities over a step dt
/// follow from dt (frames missed or of any rate) and not from a frame count.
///
/// Each step mixes the two models' estimates by the probabilities of having switched, predicts
/// each with its own model, and weighs them by how well each predicted the measurement (its
/// Gaussian likelihood, in logarithms so that neither underflows). The estimate the other
/// components see is the mixture's mean and covariance (spread of the means included); the
/// association gates on it, so a gate widens as soon as the manoeuvre becomes likely.
/// Both models move in straight lines, so extrapolating the mixture to the jets is the same
/// constant-velocity flight as for "cv" (prediction.h).
class InteractingMultipleModelFilter final : public MotionFilter {
public:
  /// Throws std::invalid_argument on a density that is negative or not finite, or times that
  /// are not finite and > 0.
  InteractingMultipleModelFilter(ConstantVelocityModel steady, ManoeuvreModel manoeuvre,
                                 PositionMeasurementModel measurement);

  /// Switching probabilities over dt: entry (i, j) is P(mode j at t + dt | mode i at t).
  Eigen::Matrix2d transition_probabilities(double dt) const;

  FilterState start(const Estimate& initial) const override;
  FilterState predict(const FilterState& state, double dt) const override;
  Innovation innovation(const FilterState& predicted) const override;
  FilterState update(const FilterState& predicted, const Innovation& innovation, const Position& z) const override;
  double measurement_sigma() const override { return steady_.measurement().sigma; }
  void set_measurement_sigma(double sigma) override;

  /// The long-run probability of the steady mode: quiet_time / (quiet_time + manoeuvre_time).
  double stationary_steady_probability() const;

private:
  KalmanFilter steady_;
  KalmanFilter manoeuvring_;
  ManoeuvreModel manoeuvre_;
};

}  // namespace sorter::tracking
