// SPDX-License-Identifier: GPL-3.0-or-later
// The predictive tracker: coincident detections merged, filter, association, track management,
// prediction and valve scheduling, one frame at a time. Used alike by `serve` and `replay`.
#pragma once

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "sorter/exchange/frame_file.h"
#include "sorter/exchange/nozzle_file.h"
#include "sorter/tracking/association.h"
#include "sorter/tracking/coincidence.h"
#include "sorter/tracking/measurement_noise.h"
#include "sorter/tracking/motion_filter.h"
#include "sorter/tracking/prediction.h"
#include "sorter/tracking/track_manager.h"

namespace sorter::tracking {

struct TrackerParameters {
  MotionFilterParameters motion;  ///< motion.measurement.sigma: the camera's, or the estimate's prior
  bool estimate_measurement_noise = true;  ///< estimate sigma online (MeasurementNoiseEstimator)
  AssociationParameters association;
  TrackManagementParameters management;
  NozzleBar bar;
  BeltFlight flight;
  ValveParameters valves;
  double min_exit_speed = 0.05;  ///< slower exiting tracks get no prediction [m/s]
};

/// One row of the predictions CSV (docs/protocol.md).
struct Prediction {
  long track = 0;
  int color = 0;
  double t_exit = 0.0, x_exit = 0.0, y_exit = 0.0, vx = 0.0, vy = 0.0;
  double t_bar = 0.0, y_bar = 0.0;
  int nozzle = 0;  ///< the valve at y_bar, whatever the colour (commands say which opened)
  long last_frame = 0;
  int last_row = 0;
};

struct FrameResult {
  long frame = 0;
  std::vector<Prediction> predictions;             ///< tracks that left the window in this frame
  std::vector<exchange::ValveCommand> commands;    ///< valve commands decided on this frame
  long unpredictable_exits = 0;                    ///< confirmed exits slower than min_exit_speed
  long merged_detections = 0;                      ///< detections dropped as coincident with a kept one
};

/// A frame the tracker cannot take: its time does not advance or is not a camera's, or a
/// detection is not finite or lies beyond the protocol's range. The tracker is left unchanged.
class RefusedFrame : public std::invalid_argument {
public:
  static constexpr int time_row = -1;  ///< row() when the frame's time is at fault

  RefusedFrame(int row, const std::string& message) : std::invalid_argument(message), row_(row) {}
  /// The 0-based detection at fault, or time_row.
  int row() const noexcept { return row_; }

private:
  int row_;
};

class Tracker {
public:
  /// Detections closer than this fraction of --measurement-sigma (0.3 µm by default, three times
  /// the 0.1 µm the protocol's writer resolves) are one point up to rounding: one body reported
  /// twice. Random or real crowds never come that close; the filter could not tell such copies
  /// apart anyway (squared Mahalanobis distance <= 1e-6, S being >= sigma^2).
  static constexpr double coincidence_fraction = 1e-3;

  explicit Tracker(const TrackerParameters& parameters);
  Tracker(const Tracker&) = delete;  // the manager refers to the filter
  Tracker& operator=(const Tracker&) = delete;

  /// Processes the next frame. Throws RefusedFrame if its time is not after the previous
  /// frame's or it holds what no camera sees (the tracker's state is unchanged then). The
  /// result stays valid until the next call.
  const FrameResult& process(const exchange::Frame& frame);

  const std::vector<Track>& tracks() const noexcept { return manager_.tracks(); }
  const TrackManager& manager() const noexcept { return manager_; }
  const GlobalNearestNeighbour& association() const noexcept { return association_; }
  const TrackerParameters& parameters() const noexcept { return parameters_; }
  /// The measurement noise the filter uses now [m]: the given one, or the current estimate.
  double measurement_sigma() const { return filter_->measurement_sigma(); }

private:
  void update_measurement_noise(long frame);

  TrackerParameters parameters_;
  std::unique_ptr<MotionFilter> filter_;
  GlobalNearestNeighbour association_;
  TrackManager manager_;
  ValveScheduler valves_;
  CoincidenceMerger coincidence_;
  MeasurementNoiseEstimator noise_;
  std::optional<double> last_time_;
  std::vector<Position> detected_;  ///< every detection of the frame, by row
  std::vector<Measurement> measurements_;
  std::vector<Position> positions_;
  std::vector<Track> exited_;
  FrameResult result_;
};

}  // namespace sorter::tracking
