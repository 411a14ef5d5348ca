// SPDX-License-Identifier: GPL-3.0-or-later
// The tests' own synthetic belt scene: particles that arrive slower than the belt, relax to
// belt speed and lose their lateral motion, seen by an area camera as unlabeled, noisy,
// shuffled frames. Ground truth (crossing of x = 0 and of the nozzle bar) is analytic.
#pragma once

#include <vector>

#include "sorter/exchange/frame_file.h"

namespace sorter::tracking::testing {

struct BeltSceneParameters {
  double duration = 2.0;              ///< seconds of particle arrivals
  double arrival_rate = 500.0;        ///< particles per second
  double window_length = 0.10;        ///< camera window x in [-W, 0]
  double frame_rate = 200.0;
  double start_x = -0.25;             ///< where particles land from the slide
  double belt_speed = 1.1;
  double entry_speed_min = 0.5, entry_speed_max = 1.0;  ///< vx when landing on the belt
  /// Rolling, bouncing particles (peppercorns) never quite reach belt speed: each relaxes to
  /// belt_speed (1 - slip) with slip uniform in [0, slip_max], and to a lateral drift
  /// N(0, lateral_drift_sigma). The default spread makes line scan's deviation at the bar
  /// resemble the paper's (about +-8 ms whiskers); it is the scene's input, not the tracker's.
  double slip_max = 0.15;
  double lateral_drift_sigma = 0.03;  ///< [m/s]
  double relaxation_time = 0.08;      ///< vx -> its terminal speed [s]
  double lateral_speed_sigma = 0.05;  ///< initial vy [m/s]
  double lateral_relaxation_time = 0.1;
  double half_width = 0.08;           ///< landing y uniform in [-h, h]
  double noise_sigma = 1e-4;          ///< camera centroid jitter per axis [m]
  double detection_probability = 0.99;
  double red_fraction = 0.2;
  double bar_x = 0.075;
  unsigned seed = 1;
};

struct SceneParticle {
  double t_land = 0.0, y_land = 0.0, vx0 = 0.0, vy0 = 0.0;
  double vx_terminal = 0.0, vy_terminal = 0.0;
  int color = 0;
  // Analytic ground truth.
  double t_end = 0.0, y_end = 0.0, vx_end = 0.0, vy_end = 0.0;  ///< at the belt end x = 0
  double t_bar = 0.0, y_bar = 0.0;  ///< at the nozzle bar (straight flight from the belt end)

  double x_at(double t, const BeltSceneParameters& p) const;
  double y_at(double t, const BeltSceneParameters& p) const;
};

struct BeltScene {
  std::vector<SceneParticle> particles;
  std::vector<exchange::Frame> frames;
  /// particle_of_row[k][r]: which particle made data line r of frame k.
  std::vector<std::vector<int>> particle_of_row;
};

BeltScene make_belt_scene(const BeltSceneParameters& parameters);

/// The mean belt-end speed of all particles: the line-scan model's v_pr ("preliminary run").
double mean_end_speed(const BeltScene& scene);

struct BoxStatistics {
  double median = 0.0, q1 = 0.0, q3 = 0.0, iqr = 0.0, whisker_low = 0.0, whisker_high = 0.0;
};
/// Box-plot statistics as in docs/evaluation.md (whiskers to the last point within 1.5 IQR).
BoxStatistics box_statistics(std::vector<double> values);

}  // namespace sorter::tracking::testing
