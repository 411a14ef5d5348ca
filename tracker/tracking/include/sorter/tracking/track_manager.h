// SPDX-License-Identifier: GPL-3.0-or-later
// Track management: birth, confirmation, misses, deletion and exit from the camera window.
#pragma once

#include <array>
#include <cstddef>
#include <utility>
#include <vector>

#include "sorter/tracking/measurement_noise.h"
#include "sorter/tracking/motion_filter.h"
#include "sorter/tracking/unset.h"

namespace sorter::tracking {

struct TrackManagementParameters {
  int confirm_hits = 3;          ///< measurements before a tentative track is confirmed
  int max_misses = 3;            ///< consecutive misses after which a confirmed track is dropped
  double window_x_max = unset;   ///< downstream edge of the camera window [m] (the scene's)
  double belt_speed = unset;     ///< initial velocity guess along x [m/s] (the scene's belt)
  double initial_speed_sigma_x = 0.3;  ///< uncertainty of that guess [m/s]
  double initial_speed_sigma_y = 0.1;  ///< uncertainty of the initial vy = 0 [m/s]
  int speed_history = 32;        ///< confirmed exits whose median vx becomes the new guess
};

/// The running median of the x velocity of recently exited confirmed tracks, used as the
/// velocity guess for new tracks (the belt-speed guess until enough tracks have exited).
class BeltSpeedEstimate {
public:
  BeltSpeedEstimate(double initial_guess, int history);
  void add(double vx);
  double guess() const noexcept { return guess_; }

private:
  std::vector<double> recent_;  ///< ring buffer
  std::vector<double> scratch_;
  std::size_t next_ = 0;
  std::size_t filled_ = 0;
  double guess_;
};

struct Track {
  long id = 0;
  FilterState state;        ///< filtered state at the last measurement (state.estimate: [x, vx, y, vy])
  double last_time = 0.0;   ///< time of the last measurement [s]
  long last_frame = 0;      ///< frame of the last measurement
  int last_row = 0;         ///< 0-based data line of the last measurement in that frame
  int hits = 0;
  int consecutive_misses = 0;
  bool confirmed = false;
  std::vector<std::pair<int, int>> color_votes;  ///< (colour class, measurements)
  /// The last three measurements, oldest first; the last min(hits, 3) entries hold one.
  std::array<TimedPosition, 3> recent;

  /// Appends a measurement to `recent`, dropping the oldest.
  void remember(double t, const Position& z);

  void vote(int color);
  /// The colour seen most often; a tie goes to the smaller class number.
  int majority_color() const;
};

/// A measurement as the manager needs it.
struct Measurement {
  Position position = Position::Zero();
  int color = 0;
  int row = 0;  ///< its 0-based data line in the frame (Track::last_row)
};

/// Owns the tracks. Per frame: predict() every track to the frame time, let the association
/// decide, then apply() updates, misses, exits, deletions and births.
class TrackManager {
public:
  TrackManager(TrackManagementParameters parameters, const MotionFilter& filter);

  const TrackManagementParameters& parameters() const noexcept { return parameters_; }
  const std::vector<Track>& tracks() const noexcept { return tracks_; }
  double speed_guess() const noexcept { return speed_.guess(); }

  /// Innovations of every track at `time` (in the order of tracks()).
  const std::vector<Innovation>& predict(double time);

  /// `measurement_of_track[t]` from the association (-1: missed). Tracks that are missed and
  /// predicted beyond window_x_max leave the window: confirmed ones go to `exited`
  /// (with their last filtered state), tentative ones are dropped. Unassigned measurements
  /// start tentative tracks.
  void apply(long frame, double time, const std::vector<Measurement>& measurements,
             const std::vector<int>& measurement_of_track, const std::vector<int>& track_of_measurement,
             std::vector<Track>& exited);

private:
  TrackManagementParameters parameters_;
  const MotionFilter& filter_;
  BeltSpeedEstimate speed_;
  std::vector<Track> tracks_;
  std::vector<FilterState> predicted_;
  std::vector<Innovation> innovations_;
  long next_id_ = 0;
};

}  // namespace sorter::tracking
