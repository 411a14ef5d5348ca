// SPDX-License-Identifier: GPL-3.0-or-later
// The flight from the belt end to the jets. Every predictor (the tracker, sorter/predict's line
// scan and ideal CV) and the ground truth use this one description, so that the valves are timed
// for the surface the jets actually blow in (docs/separation.md).
#pragma once

#include <optional>

#include "sorter/tracking/unset.h"

namespace sorter::tracking {

/// The surface the valves blow in: the plane that holds every jet's axis. The bar runs along y,
/// so the plane is the line through (x, z) along the jets' unit direction (dir_x, dir_z), swept
/// along y. Vertical jets, dir = (0, 1), make it the plane x = const of the paper's prediction.
struct JetPlane {
  // The scene's, no default (scripts/make-geometry writes them: tracker.args); NaN until set,
  // which validate() refuses.
  double x = unset;      ///< where the jets' axes meet the scene's mean flight path [m]
  double z = unset;      ///< height of that point [m]; irrelevant for vertical jets
  double dir_x = unset;  ///< the jets' direction in the x-z plane (any length), blowing upwards
  double dir_z = unset;

  /// > 0 beyond the jets (downstream), < 0 before them: the distance [m] times |dir|.
  double signed_distance(double px, double pz) const noexcept { return dir_z * (px - x) - dir_x * (pz - z); }
  /// Throws std::invalid_argument unless finite with dir_z > 0.
  void validate() const;
};

/// A body's centre of mass at one instant of its flight [s, m, m/s].
struct FlightState {
  double t = 0.0, x = 0.0, y = 0.0, z = 0.0, vx = 0.0, vy = 0.0, vz = 0.0;
};

/// The filtered state at a track's last measurement, or where the track's motion model takes it
/// to the belt end (MotionFilter::ride_to_belt_end).
struct ExitState {
  double t = 0.0, x = 0.0, y = 0.0, vx = 0.0, vy = 0.0;
};

/// The flight beyond the belt end: constant velocity along x and y (the paper's constant-velocity
/// model) and free fall in height, x = x0 + vx s, y = y0 + vy s, z = z0 + vz s - g s^2 / 2. Air
/// drag is left out (docs/separation.md measures what that costs). Returns the state where the
/// path first crosses `plane` from before to beyond it at s >= 0; nothing if it never does or the
/// start is not finite. For vertical jets this is s = (plane.x - x0) / vx, whatever the height.
std::optional<FlightState> meet_jet_plane(const FlightState& start, const JetPlane& plane, double gravity);

/// What a camera that cannot see height knows of a body's flight: it rides the belt at its
/// measured velocity (vx, vy) until the belt end and leaves it from the scene's release height
/// with no vertical speed. `release_z` is the height at which the scene's mean flight path leaves
/// the belt (scripts/make-geometry: the ballistic path at the mean belt-end speed through the
/// jets' aim point).
struct BeltFlight {
  JetPlane jets;
  double belt_end_x = unset;  ///< [m]
  double release_z = unset;   ///< [m]
  double gravity = 9.81;    ///< [m/s^2], along -z

  /// Throws std::invalid_argument for a non-finite value, gravity < 0 or jets.validate().
  void validate() const;
  /// The crossing of the jets' plane of a body seen at (t, x, y) with velocity (vx, vy); nothing
  /// unless vx > 0 and the state is finite.
  std::optional<FlightState> meet_jets(double t, double x, double y, double vx, double vy) const;
};

}  // namespace sorter::tracking
