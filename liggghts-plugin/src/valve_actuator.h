// SPDX-License-Identifier: GPL-3.0-or-later
// The contract between the fixes that decide valve openings (sorter/camera with the tracker,
// sorter/predict) and the fix that blows (sorter/nozzlebar). They find the actuator by fix ID.
#ifndef LMP_SORTER_VALVE_ACTUATOR_H
#define LMP_SORTER_VALVE_ACTUATOR_H

#include "sorter/tracking/flight.h"

#include <optional>

namespace LAMMPS_NS {

class ValveActuator {
 public:
  virtual ~ValveActuator() = default;

  virtual int valve_count() const = 0;

  // The valve whose strip of the belt width contains y (floor((y - y_min) / pitch), clamped to
  // the bar; docs/protocol.md, 'Valves').
  virtual int valve_at(double y) const = 0;

  // Opens `valve` over [t_open, t_close] in simulation time [s]. An opening that begins
  // before the current time is applied from now on and counted as late; one that has ended
  // already is counted as late and dropped. A valve outside 0..valve_count()-1 is an error.
  virtual void schedule_opening(int valve, double t_open, double t_close) = 0;

  // The plane that holds the jets' axes, for a bar along y with jets in the x-z plane: whoever
  // times the openings checks that it times them for this plane. Nothing for other placements.
  virtual std::optional<sorter::tracking::JetPlane> jet_plane() const = 0;
};

}  // namespace LAMMPS_NS

#endif
