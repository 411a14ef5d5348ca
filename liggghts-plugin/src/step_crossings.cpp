// SPDX-License-Identifier: GPL-3.0-or-later
#include "step_crossings.h"

#include "atom.h"
#include "error.h"
#include "fix_multisphere.h"
#include "lammps.h"
#include "multisphere.h"

#include <string>

namespace LAMMPS_NS {

void StepCrossings::check_scene(LAMMPS *lmp, const char *style) {
  if (lmp->atom->map_style == 0)
    lmp->error->all(FLERR, (std::string("Fix ") + style +
                            ": needs an atom map to find the bodies that crossed a plane: put "
                            "'atom_modify map array' before the simulation box is created").c_str());
}

void StepCrossings::detect(const BodyAccess &bodies, int groupbit, double dt, double t_end) {
  found_.clear();
  fraction_.clear();
  const int n_planes = static_cast<int>(planes_.size());
  const int n_all = n_planes + static_cast<int>(jets_.size());
  for (const BodyState &b : bodies.bodies()) {
    if (!(b.mask & groupbit)) continue;
    double start[3];
    for (int k = 0; k < 3; ++k) start[k] = b.x[k] - dt * b.v[k];
    for (int p = 0; p < n_all; ++p) {
      // Signed distances before and after the step: along dim, or from a jets' plane.
      double before, after;
      if (p < n_planes) {
        before = start[dim_] - planes_[p];
        after = b.x[dim_] - planes_[p];
      } else {
        const sorter::tracking::JetPlane &jet = jets_[p - n_planes];
        before = jet.signed_distance(start[0], start[2]);
        after = jet.signed_distance(b.x[0], b.x[2]);
      }
      if ((before < 0.0) == (after < 0.0)) continue;
      const double f = before / (before - after);
      PlaneCrossing c{};
      c.body = b;
      c.plane = p;
      c.direction = after >= 0.0 ? 1 : -1;
      c.t = t_end - (1.0 - f) * dt;
      for (int k = 0; k < 3; ++k) c.x[k] = b.x[k] - (1.0 - f) * dt * b.v[k];
      if (p < n_planes) c.x[dim_] = planes_[p];
      found_.push_back(c);
      fraction_.push_back(f);
    }
  }
}

const std::vector<PlaneCrossing> &StepCrossings::complete(LAMMPS *lmp, const BodyAccess &bodies) {
  // Bodies are not exchanged between post_force and end_of_step: the owner still holds each one.
  for (std::size_t n = 0; n < found_.size(); ++n) {
    PlaneCrossing &c = found_[n];
    double v_end[3] = {c.body.v[0], c.body.v[1], c.body.v[2]};  // mid-step, should the body be gone
    if (c.body.clump) {
      Multisphere &ms = bodies.multisphere()->data();
      const int ib = ms.map(c.body.tag);
      if (ib >= 0) ms.vcm(v_end, ib);
    } else {
      const int i = lmp->atom->map(c.body.tag);
      if (i >= 0)
        for (int k = 0; k < 3; ++k) v_end[k] = lmp->atom->v[i][k];
    }
    for (int k = 0; k < 3; ++k) {
      const double v_half = c.body.v[k];
      const double v_start = 2.0 * v_half - v_end[k];
      c.v[k] = v_start + fraction_[n] * (v_end[k] - v_start);
      c.body.v[k] = v_end[k];
    }
  }
  return found_;
}

}  // namespace LAMMPS_NS
