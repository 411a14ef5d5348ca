// SPDX-License-Identifier: GPL-3.0-or-later
#include "sorter/tracking/relaxation_filter.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace sorter::tracking {

RelaxationFilter::RelaxationFilter(ConstantVelocityModel noise, double relaxation_time, double belt_speed,
                                   PositionMeasurementModel measurement)
    : SingleModelFilter(noise, measurement), noise_(noise), tau_(relaxation_time), belt_speed_(belt_speed) {
  if (!(tau_ > 0.0) || !std::isfinite(tau_)) {
    throw std::invalid_argument("belt relaxation: the relaxation time must be finite and > 0");
  }
  if (!(belt_speed_ > 0.0) || !std::isfinite(belt_speed_)) {
    throw std::invalid_argument("belt relaxation: the belt speed must be finite and > 0 (the scene's --belt-speed)");
  }
}

Covariance RelaxationFilter::process_noise(double dt) const {
  const double h = dt / tau_;
  const double one_minus_e = -std::expm1(-h);
  const double one_minus_e2 = -std::expm1(-2.0 * h);
  // h - 2 (1 - e) + (1 - e^2) / 2 loses its first two orders to cancellation for small h: there,
  // its series, sum over n >= 3 of (-1)^n (2 - 2^(n-1)) h^n / n!, to h^8 (error below 1e-14).
  const double bracket =
      h < 1e-2 ? h * h * h * (1.0 / 3.0 + h * (-1.0 / 4.0 + h * (7.0 / 60.0 + h * (-1.0 / 24.0 + h * (31.0 / 2520.0 - h / 320.0)))))
               : h - 2.0 * one_minus_e + 0.5 * one_minus_e2;
  const double xx = tau_ * tau_ * tau_ * bracket;
  const double xv = 0.5 * tau_ * tau_ * one_minus_e * one_minus_e;
  const double vv = 0.5 * tau_ * one_minus_e2;
  Covariance q = Covariance::Zero();
  q(0, 0) = noise_.acceleration_density_x * xx;
  q(0, 1) = q(1, 0) = noise_.acceleration_density_x * xv;
  q(1, 1) = noise_.acceleration_density_x * vv;
  q(2, 2) = noise_.acceleration_density_y * xx;
  q(2, 3) = q(3, 2) = noise_.acceleration_density_y * xv;
  q(3, 3) = noise_.acceleration_density_y * vv;
  return q;
}

FilterState RelaxationFilter::predict(const FilterState& state, double dt) const {
  if (!(dt > 0.0) || !std::isfinite(dt)) {
    throw std::invalid_argument("belt relaxation: prediction needs a finite time step > 0, got " + std::to_string(dt));
  }
  const double e = std::exp(-dt / tau_);
  const double g = -tau_ * std::expm1(-dt / tau_);  // tau (1 - e)
  const double u = belt_speed_;
  const State& m = state.estimate.mean;
  FilterState out;
  Estimate& p = out.estimate;
  p.mean << m(0) + u * dt + (m(1) - u) * g, u + (m(1) - u) * e, m(2) + m(3) * g, m(3) * e;
  // A = [[1, g], [0, e]] per axis: A P A^T by rows, then by columns.
  Covariance& c = p.covariance;
  c = state.estimate.covariance;
  c.row(0) += g * c.row(1);
  c.row(1) *= e;
  c.row(2) += g * c.row(3);
  c.row(3) *= e;
  c.col(0) += g * c.col(1);
  c.col(1) *= e;
  c.col(2) += g * c.col(3);
  c.col(3) *= e;
  c += process_noise(dt);
  mirror_upper(c);
  require_finite(p, "belt relaxation prediction");
  return out;
}

// x(s) = x + u s + (vx - u) tau (1 - e^(-s/tau)) grows with s at v(s) = u + (vx - u) e^(-s/tau),
// which lies between vx and u: the time to the belt end lies between d / max(vx, u) and
// d / min(vx, u), and Newton's method is kept inside that bracket.
ExitState RelaxationFilter::ride_to_belt_end(const ExitState& s, double belt_end_x) const {
  const double d = belt_end_x - s.x;
  if (!(s.vx > 0.0) || !std::isfinite(s.vx) || !std::isfinite(s.vy) || !std::isfinite(s.t) || !(d > 0.0) ||
      !std::isfinite(d)) {
    return s;  // beyond the belt end already, not moving downstream, or not finite: the flight's checks decide
  }
  const double u = belt_speed_;
  double low = d / std::max(s.vx, u), high = d / std::min(s.vx, u);
  double time = d / s.vx;
  for (int iteration = 0; iteration < 100; ++iteration) {
    const double miss = u * time - (s.vx - u) * tau_ * std::expm1(-time / tau_) - d;
    if (miss == 0.0) break;
    (miss > 0.0 ? high : low) = time;
    double next = time - miss / (u + (s.vx - u) * std::exp(-time / tau_));
    if (!(next > low && next < high)) next = 0.5 * (low + high);
    const bool converged = std::fabs(next - time) <= 1e-14 * time;
    time = next;
    if (converged) break;
  }
  const double decay = std::exp(-time / tau_);
  const double g = -tau_ * std::expm1(-time / tau_);
  return ExitState{s.t + time, belt_end_x, s.y + s.vy * g, u + (s.vx - u) * decay, s.vy * decay};
}

}  // namespace sorter::tracking
