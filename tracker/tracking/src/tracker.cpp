// SPDX-License-Identifier: GPL-3.0-or-later
#include "sorter/tracking/tracker.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "sorter/exchange/text_format.h"

namespace sorter::tracking {

namespace {

bool within(double value, double limit) { return std::fabs(value) <= limit; }  // false for NaN

std::string range_text(double limit, const char* unit) {
  return "from " + exchange::short_number(-limit) + " to " + exchange::short_number(limit) + " " + unit;
}

// What the frame parser guarantees, checked again for frames built in code.
void require_camera_frame(const exchange::Frame& frame, std::optional<double> last_time) {
  if (!within(frame.time, exchange::max_abs_time)) {
    throw RefusedFrame(RefusedFrame::time_row, "expected a frame time " + range_text(exchange::max_abs_time, "s") +
                                                   ", found " + exchange::short_number(frame.time));
  }
  if (last_time && !(frame.time > *last_time)) {
    throw RefusedFrame(RefusedFrame::time_row, "expected a time after " + exchange::format_fixed(*last_time, 9) +
                                                   " s (the previous frame's), found " +
                                                   exchange::format_fixed(frame.time, 9));
  }
  for (std::size_t m = 0; m < frame.detections.size(); ++m) {
    const exchange::Detection& d = frame.detections[m];
    if (!within(d.x, exchange::max_abs_coordinate) || !within(d.y, exchange::max_abs_coordinate)) {
      throw RefusedFrame(static_cast<int>(m), "detection " + std::to_string(m) + ": expected x and y " +
                                                  range_text(exchange::max_abs_coordinate, "m") + ", found " +
                                                  exchange::short_number(d.x) + " " + exchange::short_number(d.y));
    }
  }
}

}  // namespace

Tracker::Tracker(const TrackerParameters& parameters)
    : parameters_(parameters),
      filter_(make_motion_filter(parameters.motion, parameters.management.belt_speed)),
      association_(parameters.association),
      manager_(parameters.management, *filter_),
      valves_(parameters.valves, parameters.bar),
      coincidence_(parameters.motion.measurement.sigma * coincidence_fraction),
      noise_(MeasurementNoiseParameters{parameters.motion.measurement.sigma}) {
  parameters_.flight.validate();
  if (!(parameters_.min_exit_speed > 0.0)) throw std::invalid_argument("minimum exit speed must be > 0");
}

// Confirmed tracks only: a tentative one may hold a wrong association. The filter takes the
// new estimate from the next frame on.
void Tracker::update_measurement_noise(long frame) {
  for (const Track& track : manager_.tracks()) {
    if (!track.confirmed || track.last_frame != frame || track.hits < 3) continue;
    noise_.add(track.recent[0], track.recent[1], track.recent[2]);
  }
  if (noise_.refresh()) filter_->set_measurement_sigma(noise_.sigma());
}

const FrameResult& Tracker::process(const exchange::Frame& frame) {
  require_camera_frame(frame, last_time_);
  detected_.resize(frame.detections.size());
  for (std::size_t row = 0; row < frame.detections.size(); ++row) {
    detected_[row] << frame.detections[row].x, frame.detections[row].y;
  }
  const std::vector<int>& kept = coincidence_.keep(detected_);
  measurements_.resize(kept.size());
  positions_.resize(kept.size());
  for (std::size_t m = 0; m < kept.size(); ++m) {
    positions_[m] = detected_[kept[m]];
    measurements_[m] = {positions_[m], frame.detections[kept[m]].color, kept[m]};
  }

  last_time_ = frame.time;

  const std::vector<Innovation>& innovations = manager_.predict(frame.time);
  const std::vector<int>& measurement_of_track = association_.associate(innovations, positions_);
  exited_.clear();
  manager_.apply(frame.index, frame.time, measurements_, measurement_of_track, association_.track_of_measurement(),
                 exited_);
  if (parameters_.estimate_measurement_noise) update_measurement_noise(frame.index);

  result_.frame = frame.index;
  result_.predictions.clear();
  result_.commands.clear();
  result_.unpredictable_exits = 0;
  result_.merged_detections = static_cast<long>(frame.detections.size() - kept.size());
  for (const Track& track : exited_) {
    const State& mean = track.state.estimate.mean;
    const ExitState state{track.last_time, mean(0), mean(2), mean(1), mean(3)};
    const std::optional<BarCrossing> crossing =
        predict_bar_crossing(filter_->ride_to_belt_end(state, parameters_.flight.belt_end_x), parameters_.bar,
                             parameters_.flight, parameters_.min_exit_speed);
    if (!crossing) {
      ++result_.unpredictable_exits;
      continue;
    }
    Prediction p;
    p.track = track.id;
    p.color = track.majority_color();
    p.t_exit = state.t;
    p.x_exit = state.x;
    p.y_exit = state.y;
    p.vx = state.vx;
    p.vy = state.vy;
    p.t_bar = crossing->t;
    p.y_bar = crossing->y;
    p.nozzle = crossing->nozzle;
    p.last_frame = track.last_frame;
    p.last_row = track.last_row;
    result_.predictions.push_back(p);
    valves_.schedule(p.color, *crossing, result_.commands);
  }
  return result_;
}

}  // namespace sorter::tracking
