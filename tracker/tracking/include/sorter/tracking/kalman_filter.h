// SPDX-License-Identifier: GPL-3.0-or-later
// Constant-velocity motion model and Kalman filter on the state [x, vx, y, vy] (paper eq. 13-15).
#pragma once

#include <Eigen/Core>

namespace sorter::tracking {

using State = Eigen::Matrix<double, 4, 1>;       ///< [x, vx, y, vy] in m and m/s
using Covariance = Eigen::Matrix<double, 4, 4>;
using Position = Eigen::Matrix<double, 2, 1>;    ///< a measured centre [x, y]
using Covariance2 = Eigen::Matrix<double, 2, 2>;
using Gain = Eigen::Matrix<double, 4, 2>;

/// Copies the upper triangle onto the lower: a computed covariance, a few ulps from symmetric
/// after rounding, made exactly symmetric.
void mirror_upper(Covariance& p);

/// A Gaussian estimate of one particle's state.
struct Estimate {
  State mean = State::Zero();
  Covariance covariance = Covariance::Identity();
};

/// Throws std::invalid_argument, "WHERE: state is not finite" (or covariance), unless every entry
/// of the estimate is finite: no NaN leaves a filter step silently.
void require_finite(const Estimate& estimate, const char* where);

/// Constant velocity with continuous white-noise acceleration of spectral density q per axis.
/// The discretisation is exact for any dt: Q = q [[dt^3/3, dt^2/2], [dt^2/2, dt]] per axis,
/// the covariance of the integrated acceleration noise over dt (paper eq. 14: B w).
struct ConstantVelocityModel {
  double acceleration_density_x = 0.01;  ///< q_x [m^2/s^3]
  double acceleration_density_y = 0.01;  ///< q_y [m^2/s^3]

  Covariance process_noise(double dt) const;
};

/// The camera measures the centre only: z = H x + v, v ~ N(0, R), R = sigma^2 I.
struct PositionMeasurementModel {
  double sigma = 3e-4;  ///< measurement standard deviation per axis [m]

  Covariance2 noise() const { return Covariance2::Identity() * (sigma * sigma); }
};

/// The predicted measurement and its covariance S = H P H^T + R for one estimate.
struct Innovation {
  Position predicted = Position::Zero();
  Covariance2 covariance = Covariance2::Identity();
  Covariance2 inverse = Covariance2::Identity();

  /// Squared Mahalanobis distance of a measurement z from the prediction.
  double squared_distance(const Position& z) const {
    const Position r = z - predicted;
    return r.dot(inverse * r);
  }
};

/// Prediction and update steps. Throws std::invalid_argument on a non-positive or
/// non-finite dt, a non-finite measurement, or a covariance that is no longer positive
/// definite, so no NaN leaves silently.
class KalmanFilter {
public:
  KalmanFilter(ConstantVelocityModel motion, PositionMeasurementModel measurement);

  const ConstantVelocityModel& motion() const noexcept { return motion_; }
  const PositionMeasurementModel& measurement() const noexcept { return measurement_; }
  /// Replaces the measurement noise (an online estimate of it). Throws std::invalid_argument
  /// unless sigma is finite and > 0.
  void set_measurement_sigma(double sigma);

  /// x <- A x, P <- A P A^T + Q(dt), with A the transition of eq. 15 (x += dt vx, y += dt vy).
  Estimate predict(const Estimate& estimate, double dt) const;
  Innovation innovation(const Estimate& estimate) const;
  /// Update with the Joseph form P <- (I - K H) P (I - K H)^T + K R K^T, which stays
  /// symmetric positive semi-definite under rounding where the short form P - K H P does not.
  Estimate update(const Estimate& estimate, const Innovation& innovation, const Position& z) const;
  Estimate update(const Estimate& estimate, const Position& z) const { return update(estimate, innovation(estimate), z); }

private:
  ConstantVelocityModel motion_;
  PositionMeasurementModel measurement_;
};

}  // namespace sorter::tracking
