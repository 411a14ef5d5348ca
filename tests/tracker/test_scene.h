// SPDX-License-Identifier: GPL-3.0-or-later
// The scene the tracker's tests run in, since the tracker has no geometry of its own: the
// synthetic belt's (synthetic_belt.h: its bar and belt speed), 16 valves over y in [-0.09, 0.09],
// vertical jets, the belt end at x = 0 where the camera window ends.
#pragma once

#include <string>
#include <vector>

#include "sorter/tracking/tracker.h"
#include "synthetic_belt.h"

namespace sorter::tracking::testing {

inline NozzleBar test_bar() { return NozzleBar{-0.09, 0.09, 16}; }

inline BeltFlight test_flight() {
  BeltFlight flight;
  flight.jets = JetPlane{BeltSceneParameters{}.bar_x, 0.0, 0.0, 1.0};
  flight.belt_end_x = 0.0;
  flight.release_z = 0.0;
  return flight;
}

inline TrackerParameters test_scene() {
  TrackerParameters p;
  p.bar = test_bar();
  p.flight = test_flight();
  p.management.window_x_max = p.flight.belt_end_x;
  p.management.belt_speed = BeltSceneParameters{}.belt_speed;
  return p;
}

/// The same scene as sorter-tracker options, to put before a test's own (the last value wins).
inline std::vector<std::string> test_scene_options() {
  const TrackerParameters p = test_scene();
  const auto text = [](double v) { return std::to_string(v); };
  return {"--bar-x", text(p.flight.jets.x), "--aim-z", "0", "--jet-dir-x", "0", "--jet-dir-z", "1",
          "--belt-end-x", "0", "--release-z", "0", "--nozzles", "16", "--y-min", "-0.09", "--y-max", "0.09",
          "--belt-speed", text(p.management.belt_speed)};
}

}  // namespace sorter::tracking::testing
