// SPDX-License-Identifier: GPL-3.0-or-later
#include "sorter/tracking/motion_filter.h"

#include <stdexcept>

#include "sorter/tracking/imm_filter.h"
#include "sorter/tracking/relaxation_filter.h"

namespace sorter::tracking {

SingleModelFilter::SingleModelFilter(ConstantVelocityModel motion, PositionMeasurementModel measurement)
    : filter_(motion, measurement) {}

FilterState SingleModelFilter::start(const Estimate& initial) const {
  FilterState state;
  state.estimate = initial;
  return state;
}

Innovation SingleModelFilter::innovation(const FilterState& predicted) const {
  return filter_.innovation(predicted.estimate);
}

FilterState SingleModelFilter::update(const FilterState& predicted, const Innovation& innovation,
                                      const Position& z) const {
  FilterState out;
  out.estimate = filter_.update(predicted.estimate, innovation, z);
  return out;
}

ConstantVelocityFilter::ConstantVelocityFilter(ConstantVelocityModel motion, PositionMeasurementModel measurement)
    : SingleModelFilter(motion, measurement) {}

FilterState ConstantVelocityFilter::predict(const FilterState& state, double dt) const {
  FilterState out;
  out.estimate = kalman().predict(state.estimate, dt);
  return out;
}

MotionModelKind motion_model_from_name(const std::string& name) {
  if (name == "cv") return MotionModelKind::constant_velocity;
  if (name == "imm") return MotionModelKind::interacting_multiple_model;
  if (name == "relaxation") return MotionModelKind::belt_relaxation;
  throw std::invalid_argument("unknown motion model '" + name + "' (expected cv, imm or relaxation)");
}

const char* motion_model_name(MotionModelKind kind) {
  switch (kind) {
    case MotionModelKind::constant_velocity: return "cv";
    case MotionModelKind::interacting_multiple_model: return "imm";
    case MotionModelKind::belt_relaxation: return "relaxation";
  }
  return "?";
}

std::unique_ptr<MotionFilter> make_motion_filter(const MotionFilterParameters& p, double belt_speed) {
  switch (p.kind) {
    case MotionModelKind::constant_velocity: return std::make_unique<ConstantVelocityFilter>(p.steady, p.measurement);
    case MotionModelKind::interacting_multiple_model:
      return std::make_unique<InteractingMultipleModelFilter>(p.steady, p.manoeuvre, p.measurement);
    case MotionModelKind::belt_relaxation:
      return std::make_unique<RelaxationFilter>(p.steady, p.relaxation_time, belt_speed, p.measurement);
  }
  throw std::invalid_argument("unknown motion model kind");
}

}  // namespace sorter::tracking
