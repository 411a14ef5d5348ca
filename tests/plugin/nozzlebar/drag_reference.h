// SPDX-License-Identifier: GPL-3.0-or-later
// The exact relaxation of a slip under a drag law, independent of sorter::drag::step_friction:
// the reference of the drag update's tests (test_drag_step.cpp) and of its benchmark
// (liggghts-plugin/bench/drag/bench_drag.cpp).
#ifndef SORTER_TESTS_DRAG_REFERENCE_H
#define SORTER_TESTS_DRAG_REFERENCE_H

#include <cmath>
#include <functional>

namespace sorter::drag::reference {

// s(dt) / s(0) of m ds/dt = -beta(s) s by classic Runge-Kutta on s itself (not on ln s, as
// step_friction does), with substeps of dt/tau below 1/400.
inline double slip_ratio(const std::function<double(double)>& beta, double mass, double s0, double dt) {
  const int n = 400 * static_cast<int>(std::ceil(beta(s0) * dt / mass)) + 400;
  const double h = dt / n;
  const auto rate = [&](double s) { return -beta(s) * s / mass; };
  double s = s0;
  for (int i = 0; i < n; ++i) {
    const double k1 = rate(s), k2 = rate(s + 0.5 * h * k1), k3 = rate(s + 0.5 * h * k2), k4 = rate(s + h * k3);
    s += h * (k1 + 2.0 * (k2 + k3) + k4) / 6.0;
  }
  return s / s0;
}

}  // namespace sorter::drag::reference

#endif
