// SPDX-License-Identifier: GPL-3.0-or-later
#include "step_crossings.h"

#include <algorithm>

namespace LAMMPS_NS {

void StepCrossings::start_step(const BodyAccess &bodies, double dt) {
  dt_ = dt;
  start_.resize(bodies.size());
  for (int i = 0; i < bodies.size(); ++i) {
    const BodyState &b = bodies[i];
    Start &s = start_[i];
    s.tag = b.tag;
    s.clump = b.clump;
    for (int k = 0; k < 3; ++k) {
      s.x[k] = b.x[k] - dt * b.v[k];
      s.v_half[k] = b.v[k];
    }
  }
}

// Bodies keep their order between post_force and end_of_step (atoms are exchanged only while
// neighbour lists are built, before the forces); search by tag only should that ever fail.
const StepCrossings::Start *StepCrossings::start_of(const BodyAccess &bodies, int i) const {
  const BodyState &b = bodies[i];
  const auto same = [&](const Start &s) { return s.tag == b.tag && s.clump == b.clump; };
  if (i < static_cast<int>(start_.size()) && same(start_[i])) return &start_[i];
  const auto it = std::find_if(start_.begin(), start_.end(), same);
  return it == start_.end() ? nullptr : &*it;  // nullptr: inserted during this step
}

void StepCrossings::find(const BodyAccess &bodies, int groupbit, int dim, const std::vector<double> &planes,
                         double t_end, std::vector<PlaneCrossing> &out) const {
  for (int i = 0; i < bodies.size(); ++i) {
    const BodyState &b = bodies[i];
    if (!(b.mask & groupbit)) continue;
    const Start *s = start_of(bodies, i);
    if (!s) continue;
    for (int p = 0; p < static_cast<int>(planes.size()); ++p) {
      const double before = s->x[dim] - planes[p];
      const double after = b.x[dim] - planes[p];
      if ((before < 0.0) == (after < 0.0)) continue;
      const double f = before / (before - after);
      PlaneCrossing c{};
      c.body = i;
      c.plane = p;
      c.direction = after >= 0.0 ? 1 : -1;
      c.t = t_end - (1.0 - f) * dt_;
      for (int k = 0; k < 3; ++k) {
        const double v_start = 2.0 * s->v_half[k] - b.v[k];
        c.x[k] = s->x[k] + f * (b.x[k] - s->x[k]);
        c.v[k] = v_start + f * (b.v[k] - v_start);
      }
      c.x[dim] = planes[p];
      out.push_back(c);
    }
  }
}

}  // namespace LAMMPS_NS
