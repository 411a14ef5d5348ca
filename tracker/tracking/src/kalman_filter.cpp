// SPDX-License-Identifier: GPL-3.0-or-later
#include "sorter/tracking/kalman_filter.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/LU>

namespace sorter::tracking {

namespace {

// H picks x and y out of [x, vx, y, vy].
constexpr int x_index = 0;
constexpr int y_index = 2;

void require_finite(const Estimate& e, const char* where) {
  if (!e.mean.allFinite()) throw std::invalid_argument(std::string(where) + ": state is not finite");
  if (!e.covariance.allFinite()) throw std::invalid_argument(std::string(where) + ": covariance is not finite");
}

}  // namespace

Covariance ConstantVelocityModel::transition(double dt) {
  Covariance a = Covariance::Identity();
  a(0, 1) = dt;
  a(2, 3) = dt;
  return a;
}

Covariance ConstantVelocityModel::process_noise(double dt) const {
  const double dt2 = dt * dt / 2.0;
  const double dt3 = dt * dt * dt / 3.0;
  Covariance q = Covariance::Zero();
  q(0, 0) = acceleration_density_x * dt3;
  q(0, 1) = q(1, 0) = acceleration_density_x * dt2;
  q(1, 1) = acceleration_density_x * dt;
  q(2, 2) = acceleration_density_y * dt3;
  q(2, 3) = q(3, 2) = acceleration_density_y * dt2;
  q(3, 3) = acceleration_density_y * dt;
  return q;
}

KalmanFilter::KalmanFilter(ConstantVelocityModel motion, PositionMeasurementModel measurement)
    : motion_(motion), measurement_(measurement) {
  if (!(motion_.acceleration_density_x >= 0.0) || !(motion_.acceleration_density_y >= 0.0) ||
      !std::isfinite(motion_.acceleration_density_x) || !std::isfinite(motion_.acceleration_density_y)) {
    throw std::invalid_argument("process noise densities must be finite and >= 0");
  }
  set_measurement_sigma(measurement_.sigma);
}

void KalmanFilter::set_measurement_sigma(double sigma) {
  if (!(sigma > 0.0) || !std::isfinite(sigma)) {
    throw std::invalid_argument("measurement noise sigma must be finite and > 0");
  }
  measurement_.sigma = sigma;
}

Estimate KalmanFilter::predict(const Estimate& estimate, double dt) const {
  if (!(dt > 0.0) || !std::isfinite(dt)) {
    throw std::invalid_argument("Kalman prediction needs a finite time step > 0, got " + std::to_string(dt));
  }
  const Covariance a = ConstantVelocityModel::transition(dt);
  Estimate out;
  out.mean = a * estimate.mean;
  out.covariance = a * estimate.covariance * a.transpose() + motion_.process_noise(dt);
  out.covariance = (0.5 * (out.covariance + out.covariance.transpose())).eval();  // eval: no aliasing
  require_finite(out, "Kalman prediction");
  return out;
}

Innovation KalmanFilter::innovation(const Estimate& estimate) const {
  Innovation s;
  s.predicted << estimate.mean(x_index), estimate.mean(y_index);
  const Covariance& p = estimate.covariance;
  s.covariance << p(x_index, x_index), p(x_index, y_index), p(y_index, x_index), p(y_index, y_index);
  s.covariance += measurement_.noise();
  // R > 0 keeps S positive definite; the determinant check catches a corrupted P.
  const double det = s.covariance.determinant();
  if (!(det > 0.0) || !std::isfinite(det)) {
    throw std::invalid_argument("innovation covariance is not positive definite");
  }
  s.inverse = s.covariance.inverse();
  return s;
}

Estimate KalmanFilter::update(const Estimate& estimate, const Innovation& s, const Position& z) const {
  if (!z.allFinite()) throw std::invalid_argument("Kalman update with a non-finite measurement");
  const Covariance& p = estimate.covariance;
  // P H^T: the x and y columns of P.
  Gain pht;
  pht.col(0) = p.col(x_index);
  pht.col(1) = p.col(y_index);
  const Gain k = pht * s.inverse;

  Estimate out;
  out.mean = estimate.mean + k * (z - s.predicted);
  Covariance i_kh = Covariance::Identity();
  i_kh.col(x_index) -= k.col(0);
  i_kh.col(y_index) -= k.col(1);
  out.covariance = i_kh * p * i_kh.transpose() + k * measurement_.noise() * k.transpose();
  out.covariance = (0.5 * (out.covariance + out.covariance.transpose())).eval();  // eval: no aliasing
  require_finite(out, "Kalman update");
  return out;
}

}  // namespace sorter::tracking
