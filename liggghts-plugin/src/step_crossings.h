// SPDX-License-Identifier: GPL-3.0-or-later
// Plane crossings of bodies within a time step, shared by the sorter fixes that act when a body
// passes a plane (the ground-truth record, the predictors, the separation record).
//
// In post_force a body's position is at t + dt and its velocity at t + dt/2 (velocity Verlet, as
// fix nve/sphere and fix multisphere integrate), so the step started at x - dt v exactly. In
// end_of_step the position and velocity are those at t + dt. A crossing is where the straight line
// between the two positions meets the plane; position and velocity there are interpolated
// linearly, with the velocity at the start of the step 2 v(t + dt/2) - v(t + dt) (exact for a
// uniform acceleration). The error is of order |a| dt^2.
#ifndef LMP_SORTER_STEP_CROSSINGS_H
#define LMP_SORTER_STEP_CROSSINGS_H

#include "body_access.h"

#include <vector>

namespace LAMMPS_NS {

struct PlaneCrossing {
  int body;       // index in the BodyAccess view at end_of_step
  int plane;      // index in the list of planes
  int direction;  // +1 towards larger coordinate, -1 towards smaller
  double t;       // time of the crossing
  double x[3];    // centre of mass at the crossing (x[dim] is the plane's coordinate)
  double v[3];    // centre-of-mass velocity at the crossing
};

class StepCrossings {
 public:
  // In post_force, after bodies.update(): remembers where each body started the step.
  void start_step(const BodyAccess &bodies, double dt);

  // In end_of_step, after bodies.update(): appends the crossings of the planes dim = planes[k] by
  // the bodies whose mask has any of `groupbit`, in the step that ends at time t_end.
  void find(const BodyAccess &bodies, int groupbit, int dim, const std::vector<double> &planes, double t_end,
            std::vector<PlaneCrossing> &out) const;

 private:
  struct Start {
    int tag;
    bool clump;
    double x[3];
    double v_half[3];
  };
  const Start *start_of(const BodyAccess &bodies, int i) const;

  double dt_ = 0.0;
  std::vector<Start> start_;
};

}  // namespace LAMMPS_NS

#endif
