// SPDX-License-Identifier: GPL-3.0-or-later
// Plane crossings of bodies within a time step, shared by the sorter fixes that act when a body
// passes a plane (the ground-truth record, the predictors, the separation record).
//
// In post_force a body's position is at t + dt and its velocity at t + dt/2 (velocity Verlet, as
// fix nve/sphere and fix multisphere integrate), so the step started at x - dt v exactly: the
// crossings of the step are found there. A crossing is where the straight line between the two
// positions meets the plane; the position there is interpolated linearly. The velocity at the end
// of the step is known only in end_of_step, where the few bodies that crossed are looked up to
// interpolate their velocity, with 2 v(t + dt/2) - v(t + dt) at the start of the step (exact for a
// uniform acceleration). The error is of order |a| dt^2.
#ifndef LMP_SORTER_STEP_CROSSINGS_H
#define LMP_SORTER_STEP_CROSSINGS_H

#include "body_access.h"

#include "sorter/tracking/flight.h"

#include <vector>

namespace LAMMPS_NS {

struct PlaneCrossing {
  BodyState body;  // the body at the end of the step (x, v as in post_force)
  int plane;       // index in the list of planes, then of the jets' planes
  int direction;   // +1 towards larger coordinate, -1 towards smaller
  double t;        // time of the crossing
  double x[3];     // centre of mass at the crossing (x[dim] is an axis plane's coordinate)
  double v[3];     // centre-of-mass velocity at the crossing (set by complete())
};

class StepCrossings {
 public:
  // The planes dim = c for every c of `planes`, then the jets' planes (tilted about y).
  StepCrossings(int dim, std::vector<double> planes, std::vector<sorter::tracking::JetPlane> jets = {})
      : dim_(dim), planes_(std::move(planes)), jets_(std::move(jets)) {}

  // For the using fix's init(): stops with an error naming `style` if the scene lacks what the
  // crossings need (an atom map, to find the crossing bodies again at the end of the step).
  static void check_scene(LAMMPS *lmp, const char *style);

  // In post_force, after bodies.update(): finds the crossings, in the step that ends at t_end, of
  // the bodies whose mask has any bit of `groupbit`.
  void detect(const BodyAccess &bodies, int groupbit, double dt, double t_end);

  // In end_of_step: the crossings found in this step, with their velocities.
  const std::vector<PlaneCrossing> &complete(LAMMPS *lmp, const BodyAccess &bodies);

 private:
  int dim_;
  std::vector<double> planes_;
  std::vector<sorter::tracking::JetPlane> jets_;
  std::vector<PlaneCrossing> found_;
  std::vector<double> fraction_;  // where in the step each crossing happened (0 start, 1 end)
};

}  // namespace LAMMPS_NS

#endif
