// SPDX-License-Identifier: GPL-3.0-or-later
// The motion model a track is filtered with, behind one interface: the track manager, the
// association and the noise estimate do not know which model it is.
#pragma once

#include <array>
#include <memory>
#include <string>

#include "sorter/tracking/flight.h"
#include "sorter/tracking/kalman_filter.h"

namespace sorter::tracking {

/// The most motion models one filter mixes (the interacting multiple model's two).
constexpr int max_motion_modes = 2;

/// What a track's filter carries from one frame to the next.
struct FilterState {
  Estimate estimate;  ///< the estimate every other component uses (the models' mixture)
  std::array<Estimate, max_motion_modes> modes;       ///< each model's own (multiple models only)
  std::array<double, max_motion_modes> probability{};  ///< each model's probability (idem)
};

class MotionFilter {
public:
  virtual ~MotionFilter() = default;

  /// The state of a track born with `initial`.
  virtual FilterState start(const Estimate& initial) const = 0;
  /// The state predicted dt [s] ahead. Throws std::invalid_argument on a dt that is not
  /// finite and > 0, and on a result that is not finite.
  virtual FilterState predict(const FilterState& state, double dt) const = 0;
  /// The predicted measurement of a predicted state, as the association gates and costs it.
  virtual Innovation innovation(const FilterState& predicted) const = 0;
  /// The state after measuring z; `innovation` is innovation(predicted).
  virtual FilterState update(const FilterState& predicted, const Innovation& innovation,
                             const Position& z) const = 0;

  virtual double measurement_sigma() const = 0;
  /// Replaces the measurement noise of every model (MeasurementNoiseEstimator's estimate).
  virtual void set_measurement_sigma(double sigma) = 0;

  /// The state at the belt end x = belt_end_x of a body that left the window in `state`, as
  /// this model moves it; the prediction to the jets starts there (Tracker). The default, for
  /// models that move in straight lines, returns `state` itself: BeltFlight::meet_jets draws
  /// the straight ride to the belt end.
  virtual ExitState ride_to_belt_end(const ExitState& state, double belt_end_x) const {
    static_cast<void>(belt_end_x);
    return state;
  }
};

/// One Kalman filter of [x, vx, y, vy] behind the interface: the start, the innovation and the
/// update are the Kalman filter's (the camera measures x and y); a model of this kind differs
/// from another only in its prediction.
class SingleModelFilter : public MotionFilter {
public:
  FilterState start(const Estimate& initial) const override;
  Innovation innovation(const FilterState& predicted) const override;
  FilterState update(const FilterState& predicted, const Innovation& innovation, const Position& z) const override;
  double measurement_sigma() const override { return filter_.measurement().sigma; }
  void set_measurement_sigma(double sigma) override { filter_.set_measurement_sigma(sigma); }

protected:
  SingleModelFilter(ConstantVelocityModel motion, PositionMeasurementModel measurement);
  const KalmanFilter& kalman() const noexcept { return filter_; }

private:
  KalmanFilter filter_;
};

/// Constant velocity alone: KalmanFilter behind the interface.
class ConstantVelocityFilter final : public SingleModelFilter {
public:
  ConstantVelocityFilter(ConstantVelocityModel motion, PositionMeasurementModel measurement);

  FilterState predict(const FilterState& state, double dt) const override;
};

enum class MotionModelKind { constant_velocity, interacting_multiple_model, belt_relaxation };

/// "cv", "imm" or "relaxation" (the names of --motion-model); throws std::invalid_argument otherwise.
MotionModelKind motion_model_from_name(const std::string& name);
const char* motion_model_name(MotionModelKind kind);

/// The two models of the interacting multiple model and how often the motion switches.
struct ManoeuvreModel {
  /// White-noise acceleration density of the manoeuvring model, both axes [m^2/s^3]: a body
  /// bouncing, rolling or settling on the belt.
  double acceleration_density = 10.0;
  double quiet_time = 0.3;       ///< mean time a body moves steadily before it manoeuvres [s]
  double manoeuvre_time = 0.02;  ///< mean time a manoeuvre lasts [s]
};

struct MotionFilterParameters {
  MotionModelKind kind = MotionModelKind::interacting_multiple_model;
  ConstantVelocityModel steady;      ///< constant velocity, the only model of "cv"
  ManoeuvreModel manoeuvre;          ///< the second model of "imm"
  double relaxation_time = 0.1;      ///< "relaxation": tau of the velocity towards the belt's [s]
  PositionMeasurementModel measurement;
};

/// The filter the parameters describe; `belt_speed` [m/s] is the scene's (only "relaxation"
/// uses it). Throws std::invalid_argument on parameters out of range.
std::unique_ptr<MotionFilter> make_motion_filter(const MotionFilterParameters& parameters, double belt_speed);

}  // namespace sorter::tracking
