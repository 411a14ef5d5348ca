// SPDX-License-Identifier: GPL-3.0-or-later
// Prediction to the jets (the tracking model, docs/separation.md) and valve scheduling.
#pragma once

#include <optional>
#include <vector>

#include "sorter/exchange/nozzle_file.h"
#include "sorter/tracking/flight.h"

namespace sorter::tracking {

/// The valves across the belt; where along the flight they blow is the BeltFlight's jets.
struct NozzleBar {
  // The scene's, no default (tracker.args); unset until given, which the scheduler refuses.
  double y_min = unset;  ///< first valve's left border [m]
  double y_max = unset;  ///< last valve's right border [m]
  int nozzles = 0;

  double pitch() const { return (y_max - y_min) / nozzles; }
  /// floor((y - y_min) / pitch), clamped to 0 .. nozzles-1. Throws std::invalid_argument for a
  /// y that is not finite, never casting a NaN.
  int nozzle_at(double y) const;
  void validate() const;  ///< throws std::invalid_argument (also for a pitch that overflows)
};

struct BarCrossing {
  double t = 0.0;  ///< predicted time at the jets' plane [s]
  double y = 0.0;  ///< predicted y there [m]
  int nozzle = 0;
};

/// The crossing of the jets' plane by `flight` (BeltFlight::meet_jets) from the filtered state;
/// for vertical jets the paper's t = t_k + (bar_x - x_k) / vx, y = y_k + vy (t - t_k). Nothing
/// when vx is below `min_speed` (the particle would never arrive, or the division would blow up)
/// or the state is not finite.
std::optional<BarCrossing> predict_bar_crossing(const ExitState& state, const NozzleBar& bar, const BeltFlight& flight,
                                                double min_speed);

struct ValveParameters {
  double duration = 0.005;  ///< activation duration d [s]: open t - d/2 to t + d/2
  int eject_color = 1;      ///< colour class to blow out
  /// When > 0: also open the neighbouring valve if the predicted y lies within this distance
  /// [m] of the valve border (a particle of this radius straddles both jets).
  double neighbor_radius = 0.0;
};

/// Turns a prediction of the eject colour into valve commands.
class ValveScheduler {
public:
  ValveScheduler(ValveParameters parameters, NozzleBar bar);
  const ValveParameters& parameters() const noexcept { return parameters_; }
  /// Appends the commands for one predicted particle of colour `color` (none unless it is
  /// the eject colour).
  void schedule(int color, const BarCrossing& crossing, std::vector<exchange::ValveCommand>& out) const;

private:
  ValveParameters parameters_;
  NozzleBar bar_;
};

}  // namespace sorter::tracking
