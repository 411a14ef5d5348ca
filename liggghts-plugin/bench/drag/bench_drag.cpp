// SPDX-License-Identifier: GPL-3.0-or-later
// sorter-bench-drag: the drag update of fix sorter/nozzlebar over one step, old and new side by
// side in one run (docs/benchmarks.md, "Drag update"; doc/fix_sorter_nozzlebar.md, "Stability").
//   accuracy   largest relative errors of the velocity change and of the slip after one step,
//              against the exact relaxation, for dt/tau = 0.01 .. 100 by drag regime
//   cost [N]   nanoseconds of CPU time per body update (friction law, step integration,
//              exponential factor), least of N repeats (default 5), old and new interleaved
// "old" freezes beta at the slip of the step's start (the update before issue 21, item 9),
// "new" is sorter::drag::step_friction. Run with `nice`; quote ratios, not absolute times.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <functional>
#include <string>
#include <vector>

#include "drag_law.h"
#include "drag_reference.h"

using namespace sorter::drag;

namespace {

constexpr double pi = 3.14159265358979323846;
constexpr double diameter = 0.004;
constexpr double mass = 50.0 * pi / 6.0 * diameter * diameter * diameter;  // a foam bead

using Law = std::function<double(double)>;

// The slip ratio w1 / w0 after one exponential update with the friction coefficient beta; the
// velocity change is w0 (1 - w1 / w0). (LIGGGHTS adds F dt / m to the velocity, which leaves an
// absolute rounding error of about 1e-16 w0 in the slip.)
double update_ratio(double beta, double dt) { return std::exp(-beta * dt / mass); }

struct Regime {
  const char* name;
  std::vector<double> reynolds;
};

void accuracy() {
  struct Body {
    double phi, phi_perp, voidfraction;
  };
  const Body bodies[] = {{1.0, 1.0, 1.0}, {0.8, 0.7, 1.0}, {0.1, 0.5, 1.0}, {0.8, 0.7, 0.6}};
  const Regime regimes[] = {{"Stokes, Re 1e-3", {1e-3}},
                            {"Re 1 to 30", {1.0, 3.0, 10.0, 30.0}},
                            {"Re 100 to 3000", {100.0, 300.0, 1000.0, 3000.0}},
                            {"Newton, Re 1e4 to 1e5", {1e4, 1e5}}};
  std::printf("Largest relative errors over one step against the exact relaxation: of the velocity change dv,\n"
              "of the slip after the step w1, and |w1 - w1_exact| as a share of the initial slip w0. 4 mm bodies:\n"
              "sphere; phi 0.8, phi_perp 0.7; phi 0.1, phi_perp 0.5; phi 0.8, phi_perp 0.7 with eps 0.6.\n"
              "Re of the initial slip; tau = m / beta(w0).\n\n");
  std::printf("| dt/tau | regime | old: dv | old: w1 | old: share of w0 | new: dv | new: w1 | new: share of w0 |\n");
  std::printf("| --- | --- | --- | --- | --- | --- | --- | --- |\n");
  for (double x : {0.01, 0.1, 1.0, 4.0, 10.0, 100.0}) {
    for (const auto& regime : regimes) {
      double worst[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
      for (const auto& body : bodies) {
        const FrictionLaw law(body.phi, body.phi_perp, air, body.voidfraction);
        const Law beta = [&](double s) { return law(s, diameter); };
        for (double re : regime.reynolds) {
          const double s0 = re * air.viscosity / (body.voidfraction * air.density * diameter);
          const double dt = x * mass / beta(s0);
          const double exact = reference::slip_ratio(beta, mass, s0, dt);
          const double ratios[2] = {update_ratio(beta(s0), dt), update_ratio(step_friction(beta, s0, mass, dt).mean, dt)};
          for (int k = 0; k < 2; ++k) {
            const double error = std::abs(ratios[k] - exact);
            worst[3 * k] = std::max(worst[3 * k], error / (1.0 - exact));
            worst[3 * k + 1] = std::max(worst[3 * k + 1], error / exact);
            worst[3 * k + 2] = std::max(worst[3 * k + 2], error);
          }
        }
      }
      std::printf("| %g | %s |", x, regime.name);
      for (double w : worst) std::printf(" %.2g %% |", 100 * w);
      std::printf("\n");
    }
  }
}

double cpu_seconds() {
  timespec now{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

void cost(int repeats) {
  const FrictionLaw law(0.8, 0.7, air, 1.0);
  // Slips from 0 to 20 m/s, as a jet's bodies have; dt set for a dt/tau at 10 m/s.
  std::vector<double> slips(4096);
  for (std::size_t i = 0; i < slips.size(); ++i) slips[i] = 20.0 * static_cast<double>((i * 2654435761u) % 4096) / 4096.0;
  std::printf("\nNanoseconds per body update (CPU time, least of %d repeats; 4096 slips from 0 to 20 m/s)\n\n", repeats);
  std::printf("| dt/tau at 10 m/s | old [ns] | new [ns] | new / old |\n| --- | --- | --- | --- |\n");
  for (double x : {1e-4, 1e-2, 0.1, 1.0, 4.0, 10.0}) {
    const double dt = x * mass / law(10.0, diameter);
    double best[2] = {HUGE_VAL, HUGE_VAL};
    volatile double sink = 0.0;
    const int sweeps = static_cast<int>(std::max(4.0, 200.0 / std::max(1.0, x)));
    for (int r = 0; r < repeats; ++r) {
      for (int variant = 0; variant < 2; ++variant) {
        const double start = cpu_seconds();
        double sum = 0.0;
        for (int sweep = 0; sweep < sweeps; ++sweep) {
          for (double s : slips) {
            const double beta = variant == 0 ? law(s, diameter)
                                             : step_friction([&](double v) { return law(v, diameter); }, s, mass, dt).mean;
            sum += beta * exponential_update_factor(beta, mass, dt) * s;
          }
        }
        sink = sink + sum;
        const double per = (cpu_seconds() - start) / (static_cast<double>(sweeps) * static_cast<double>(slips.size()));
        best[variant] = std::min(best[variant], per);
      }
    }
    std::printf("| %g | %.1f | %.1f | %.2f |\n", x, 1e9 * best[0], 1e9 * best[1], best[1] / best[0]);
  }
}

}  // namespace

int main(int argc, char** argv) {
  const std::string what = argc > 1 ? argv[1] : "";
  if (what == "accuracy") {
    accuracy();
  } else if (what == "cost") {
    cost(argc > 2 ? std::atoi(argv[2]) : 5);
  } else {
    std::fprintf(stderr, "usage: %s accuracy | cost [REPEATS]\n", argv[0]);
    return 2;
  }
  return 0;
}
