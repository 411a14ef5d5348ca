// SPDX-License-Identifier: GPL-3.0-or-later
// Belt relaxation: a body on the belt whose velocity relaxes towards the belt's, (u, 0), with a
// time constant tau (friction at the belt taking up a body that landed slower or faster, or
// sideways), and white-noise acceleration on top.
#pragma once

#include "sorter/tracking/motion_filter.h"

namespace sorter::tracking {

/// dv/dt = (u_belt - v) / tau + w per axis, the belt moving at (belt_speed, 0), w white noise of
/// the steady model's densities. Over a step dt, with e = exp(-dt / tau) and g = tau (1 - e):
///   x <- x + u dt + (vx - u) g,  vx <- u + (vx - u) e   (y and vy the same with u = 0),
/// and the process noise is the integrated Ornstein-Uhlenbeck velocity's, exact for any dt:
///   Q_vv = q tau (1 - e^2) / 2,  Q_xv = q tau^2 (1 - e)^2 / 2,
///   Q_xx = q tau^3 (h - 2 (1 - e) + (1 - e^2) / 2),  h = dt / tau,
/// which tends to constant velocity's q [dt^3/3, dt^2/2, dt] as tau grows.
class RelaxationFilter final : public SingleModelFilter {
public:
  /// Throws std::invalid_argument unless tau is finite and > 0, the belt speed finite and > 0,
  /// the densities finite and >= 0 and the measurement sigma finite and > 0.
  RelaxationFilter(ConstantVelocityModel noise, double relaxation_time, double belt_speed,
                   PositionMeasurementModel measurement);

  FilterState predict(const FilterState& state, double dt) const override;
  /// The relaxing ride to the belt end, solved for its time (Newton's method, bracketed).
  ExitState ride_to_belt_end(const ExitState& state, double belt_end_x) const override;

  /// The process noise over dt (the formulas above; a series for dt / tau < 1e-2, where they
  /// would cancel).
  Covariance process_noise(double dt) const;

private:
  ConstantVelocityModel noise_;
  double tau_;
  double belt_speed_;
};

}  // namespace sorter::tracking
