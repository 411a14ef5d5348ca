// SPDX-License-Identifier: GPL-3.0-or-later
#include "sorter/tracking/imm_filter.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/LU>

namespace sorter::tracking {

namespace {

ConstantVelocityModel manoeuvring_model(const ManoeuvreModel& m) {
  ConstantVelocityModel model;
  model.acceleration_density_x = m.acceleration_density;
  model.acceleration_density_y = m.acceleration_density;
  return model;
}

// The mean and covariance of a mixture of two Gaussians with weights w (summing to 1). With
// d = m0 - m1 the spread of the means, sum_i w_i (m_i - m)(m_i - m)^T, is w0 w1 d d^T.
static_assert(max_motion_modes == 2, "mixture() is written for two models");
Estimate mixture(const std::array<Estimate, max_motion_modes>& modes, const Eigen::Vector2d& w) {
  Estimate out;
  out.mean = w(0) * modes[0].mean + w(1) * modes[1].mean;
  const State d = modes[0].mean - modes[1].mean;
  out.covariance = w(0) * modes[0].covariance + w(1) * modes[1].covariance + (w(0) * w(1)) * (d * d.transpose());
  mirror_upper(out.covariance);
  return out;
}

Eigen::Vector2d probabilities(const FilterState& s) { return {s.probability[0], s.probability[1]}; }

void require_finite(const FilterState& s, const char* where) {
  if (!s.estimate.mean.allFinite() || !s.estimate.covariance.allFinite() ||
      !std::isfinite(s.probability[0]) || !std::isfinite(s.probability[1])) {
    throw std::invalid_argument(std::string(where) + ": state is not finite");
  }
}

}  // namespace

InteractingMultipleModelFilter::InteractingMultipleModelFilter(ConstantVelocityModel steady, ManoeuvreModel manoeuvre,
                                                               PositionMeasurementModel measurement)
    : steady_(steady, measurement), manoeuvring_(manoeuvring_model(manoeuvre), measurement), manoeuvre_(manoeuvre) {
  const auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
  if (!positive(manoeuvre_.quiet_time) || !positive(manoeuvre_.manoeuvre_time)) {
    throw std::invalid_argument("interacting multiple model: quiet and manoeuvre times must be finite and > 0");
  }
}

Eigen::Matrix2d InteractingMultipleModelFilter::transition_probabilities(double dt) const {
  // Two-state Markov chain with rates a (steady -> manoeuvre) and b (back): its exact
  // transition matrix over dt, P(stay steady) = (b + a e^{-(a+b) dt}) / (a + b) etc.
  const double a = 1.0 / manoeuvre_.quiet_time;
  const double b = 1.0 / manoeuvre_.manoeuvre_time;
  const double decay = std::exp(-(a + b) * dt);
  const double start_manoeuvre = a / (a + b) * (1.0 - decay);
  const double end_manoeuvre = b / (a + b) * (1.0 - decay);
  Eigen::Matrix2d p;
  p << 1.0 - start_manoeuvre, start_manoeuvre, end_manoeuvre, 1.0 - end_manoeuvre;
  return p;
}

double InteractingMultipleModelFilter::stationary_steady_probability() const {
  return manoeuvre_.quiet_time / (manoeuvre_.quiet_time + manoeuvre_.manoeuvre_time);
}

FilterState InteractingMultipleModelFilter::start(const Estimate& initial) const {
  FilterState state;
  state.estimate = initial;
  state.modes = {initial, initial};
  state.probability = {stationary_steady_probability(), 1.0 - stationary_steady_probability()};
  return state;
}

FilterState InteractingMultipleModelFilter::predict(const FilterState& state, double dt) const {
  if (!(dt > 0.0) || !std::isfinite(dt)) {
    throw std::invalid_argument("IMM prediction needs a finite time step > 0, got " + std::to_string(dt));
  }
  const Eigen::Matrix2d switching = transition_probabilities(dt);
  const Eigen::Vector2d mu = probabilities(state);
  const Eigen::Vector2d predicted = switching.transpose() * mu;  // c_j = sum_i p_ij mu_i
  FilterState out;
  const KalmanFilter* models[max_motion_modes] = {&steady_, &manoeuvring_};
  for (int j = 0; j < max_motion_modes; ++j) {
    // Mixing weights mu_{i|j} = p_ij mu_i / c_j; c_j > 0 as every p_ij > 0 for dt > 0.
    const Eigen::Vector2d weights = switching.col(j).cwiseProduct(mu) / predicted(j);
    out.modes[static_cast<std::size_t>(j)] = models[j]->predict(mixture(state.modes, weights), dt);
    out.probability[static_cast<std::size_t>(j)] = predicted(j);
  }
  out.estimate = mixture(out.modes, predicted);
  require_finite(out, "IMM prediction");
  return out;
}

Innovation InteractingMultipleModelFilter::innovation(const FilterState& predicted) const {
  return steady_.innovation(predicted.estimate);
}

// The mixture's innovation gated the measurement; each model weighs it by its own.
FilterState InteractingMultipleModelFilter::update(const FilterState& predicted, const Innovation&,
                                                   const Position& z) const {
  FilterState out;
  const KalmanFilter* models[max_motion_modes] = {&steady_, &manoeuvring_};
  Eigen::Vector2d log_weight;
  for (int j = 0; j < max_motion_modes; ++j) {
    const auto mode = static_cast<std::size_t>(j);
    const Innovation s = models[j]->innovation(predicted.modes[mode]);
    out.modes[mode] = models[j]->update(predicted.modes[mode], s, z);
    // log of c_j N(z; predicted_j, S_j), the constant 2 pi dropped (the same for both).
    log_weight(j) = std::log(predicted.probability[mode]) - 0.5 * s.squared_distance(z) -
                    0.5 * std::log(s.covariance.determinant());
  }
  const Eigen::Vector2d weight = (log_weight.array() - log_weight.maxCoeff()).exp();
  const Eigen::Vector2d mu = weight / weight.sum();
  out.probability = {mu(0), mu(1)};
  out.estimate = mixture(out.modes, mu);
  require_finite(out, "IMM update");
  return out;
}

void InteractingMultipleModelFilter::set_measurement_sigma(double sigma) {
  steady_.set_measurement_sigma(sigma);
  manoeuvring_.set_measurement_sigma(sigma);
}

}  // namespace sorter::tracking
