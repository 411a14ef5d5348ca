// SPDX-License-Identifier: GPL-3.0-or-later
// The motion and camera models the filter tests build their filters from.
#pragma once

#include "sorter/tracking/kalman_filter.h"

namespace sorter::tracking::testing {

/// White-noise acceleration of density q [m^2/s^3] on both axes.
inline ConstantVelocityModel white_noise(double q) {
  ConstantVelocityModel m;
  m.acceleration_density_x = q;
  m.acceleration_density_y = q;
  return m;
}

/// A camera of centroid error sigma [m] per axis.
inline PositionMeasurementModel camera(double sigma) {
  PositionMeasurementModel m;
  m.sigma = sigma;
  return m;
}

}  // namespace sorter::tracking::testing
