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

// x * 0 is 0 for every finite x and NaN for an infinity or a NaN: one vectorised sum instead of
// twenty tests with early exits.
bool all_finite(const Covariance& p) { return (p.array() * 0.0).sum() == 0.0; }
bool all_finite(const State& x) { return (x.array() * 0.0).sum() == 0.0; }

}  // namespace

void require_finite(const Estimate& e, const char* where) {
  if (!all_finite(e.mean)) throw std::invalid_argument(std::string(where) + ": state is not finite");
  if (!all_finite(e.covariance)) throw std::invalid_argument(std::string(where) + ": covariance is not finite");
}

void mirror_upper(Covariance& p) {
  for (int j = 0; j < 4; ++j) {
    for (int i = j + 1; i < 4; ++i) p(i, j) = p(j, i);
  }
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
  // The transition of eq. 15 is A = I + dt (e_x e_vx^T + e_y e_vy^T), so A x and A P A^T are
  // row and column additions: the 4 x 4 products' result at an eighth of the work.
  Estimate out = estimate;
  out.mean(x_index) += dt * estimate.mean(x_index + 1);
  out.mean(y_index) += dt * estimate.mean(y_index + 1);
  Covariance& p = out.covariance;
  p.row(x_index) += dt * p.row(x_index + 1);
  p.row(y_index) += dt * p.row(y_index + 1);
  p.col(x_index) += dt * p.col(x_index + 1);
  p.col(y_index) += dt * p.col(y_index + 1);
  p += motion_.process_noise(dt);
  mirror_upper(p);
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
  // P H^T: the x and y columns of P; H P is its transpose (P is symmetric).
  Gain pht;
  pht.col(0) = p.col(x_index);
  pht.col(1) = p.col(y_index);
  const Gain k = pht * s.inverse;

  Estimate out;
  out.mean = estimate.mean + k * (z - s.predicted);
  // Joseph form, (I - K H) P (I - K H)^T + K R K^T with R = sigma^2 I, in two rank-2 steps:
  // M = (I - K H) P = P - K (H P), then M (I - K H)^T = M - (M H^T) K^T.
  Covariance m = p;
  m.noalias() -= k * pht.transpose();
  Gain mht;
  mht.col(0) = m.col(x_index);
  mht.col(1) = m.col(y_index);
  const double sigma2 = measurement_.sigma * measurement_.sigma;
  out.covariance = m;
  out.covariance.noalias() -= mht * k.transpose();
  out.covariance.noalias() += (sigma2 * k) * k.transpose();
  mirror_upper(out.covariance);
  require_finite(out, "Kalman update");
  return out;
}

}  // namespace sorter::tracking
