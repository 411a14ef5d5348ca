// SPDX-License-Identifier: GPL-3.0-or-later
// The drag over one time step (sorter::drag::step_friction with the exponential update, as fix
// sorter/nozzlebar applies it) against the exact relaxation of the slip with the air velocity
// frozen, m dw/dt = -beta(|w|) w: closed forms for the Newton (beta ~ |w|) and Stokes (beta
// constant) laws, and for the Hoelzer-Sommerfeld law a reference integration by classic
// Runge-Kutta on |w| itself with substeps of dt/tau < 1/400, checked here against the closed forms.
//
// Required: 1 % up to dt/tau = 10 (relative error of the velocity change and of the slip after
// the step); the tests hold the update to 0.1 %. Beyond, the slip must fall monotonically and
// stay positive. The update before issue 21 (beta frozen at the step's start) was off by, at
// most over the bodies here (sorter-bench-drag accuracy):
//   dt/tau          0.01    0.1     1      4      10
//   velocity change 0.5 %   4.7 %   27 %   23 %   10 %    (Newton and Re 100 to 3000)
//   slip after      0.005 % 0.47 %  26 %   91 %   100 %   (Stokes Re 1e-3: 0.18, 1.9, 6.6 % at 1, 4, 10)
// so these tests fail with it from dt/tau = 0.01 (Newton, intermediate) and 1 (Stokes) on.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <limits>
#include <vector>

#include "drag_law.h"
#include "drag_reference.h"

using namespace sorter::drag;

namespace {

constexpr double pi = 3.14159265358979323846;
constexpr double diameter = 0.004;
constexpr double mass = 50.0 * pi / 6.0 * diameter * diameter * diameter;  // a 4 mm foam bead
constexpr double accurate = 1e-3;                                           // the tests' tolerance
// When a step relaxes the slip completely, F dt / m equals w0 up to the rounding of the products
// that make it: the slip left is then a few 1e-16 of w0, of either sign.
constexpr double rounding = 4.0 * std::numeric_limits<double>::epsilon();
const std::vector<double> accurate_stiffness = {0.01, 0.1, 1.0, 4.0, 10.0};
const std::vector<double> stable_stiffness = {100.0, 1e6};

using Law = std::function<double(double)>;

// What the fix does with one body: the force F = gain w0 over dt, and the slip it leaves,
// w1 = w0 - F dt / m (as a ratio w1 / w0).
struct Update {
  double initial;  // beta(|w0|)
  double ratio;    // w1 / w0
};
Update update(const Law& beta, double slip, double dt) {
  const StepFriction friction = step_friction(beta, slip, mass, dt);
  const double gain = friction.mean * exponential_update_factor(friction.mean, mass, dt);
  return {friction.initial, 1.0 - gain * dt / mass};
}

// dt for a given dt/tau at the slip s0, tau = m / beta(s0).
double step_for(const Law& beta, double s0, double stiffness) { return stiffness * mass / beta(s0); }

void check_accurate(const Law& beta, double s0, double stiffness, double exact) {
  const Update u = update(beta, s0, step_for(beta, s0, stiffness));
  INFO("dt/tau " << stiffness << ": slip ratio " << u.ratio << ", exact " << exact);
  CHECK(std::abs((1.0 - u.ratio) - (1.0 - exact)) <= accurate * (1.0 - exact));  // velocity change
  CHECK(std::abs(u.ratio - exact) <= accurate * exact);                          // slip after the step
}

// Monotone, bounded: 0 <= w1 <= w0 (no overshoot past the air velocity, no sign change; up to
// rounding), and, since these laws' beta grows with the slip, never more relaxation than beta
// frozen at the step's start gives, exp(-dt/tau).
void check_stable(const Law& beta, double s0, double stiffness) {
  const Update u = update(beta, s0, step_for(beta, s0, stiffness));
  INFO("slip " << s0 << " dt/tau " << stiffness << ": slip ratio " << u.ratio);
  REQUIRE(std::isfinite(u.ratio));
  CHECK(u.ratio >= -rounding);
  CHECK(u.ratio < 1.0);
  CHECK(u.ratio >= std::exp(-stiffness) * (1.0 - 1e-12) - rounding);
}

struct Body {
  double phi, phi_perp, voidfraction;
};
const Body bodies[] = {{1.0, 1.0, 1.0}, {0.8, 0.7, 1.0}, {0.1, 0.5, 1.0}, {0.8, 0.7, 0.6}};

double slip_at(double reynolds, double voidfraction) {
  return reynolds * air.viscosity / (voidfraction * air.density * diameter);
}

}  // namespace

TEST_CASE("The reference integration reproduces the Newton and Stokes closed forms", "[drag][step]") {
  const double k = 3.0;  // beta = k m s: tau = 1 / (k s)
  const Law newton = [&](double s) { return k * mass * s; };
  const Law stokes = [](double) { return 2e-6; };
  for (double x : {0.01, 1.0, 10.0, 100.0}) {
    INFO("dt/tau " << x);
    CHECK(reference::slip_ratio(newton, mass, 2.0, step_for(newton, 2.0, x)) == Approx(1.0 / (1.0 + x)).epsilon(1e-10));
    CHECK(reference::slip_ratio(stokes, mass, 2.0, step_for(stokes, 2.0, x)) == Approx(std::exp(-x)).epsilon(1e-10));
  }
}

TEST_CASE("Step drag, Newton law beta = k m |w|: w(t) = w0 / (1 + k |w0| t)", "[drag][step]") {
  const double k = 3.0;
  const Law newton = [&](double s) { return k * mass * s; };
  for (double s0 : {1e-3, 2.0, 440.0}) {
    INFO("slip " << s0);
    for (double x : accurate_stiffness) check_accurate(newton, s0, x, 1.0 / (1.0 + x));
    for (double x : stable_stiffness) check_stable(newton, s0, x);
    // Also right, to well under the requirement, at dt/tau = 100.
    CHECK(update(newton, s0, step_for(newton, s0, 100.0)).ratio == Approx(1.0 / 101.0).epsilon(accurate));
  }
}

TEST_CASE("Step drag, Stokes law (beta constant): w(t) = w0 exp(-t / tau), exact for any dt", "[drag][step]") {
  const Law stokes = [](double) { return 3.0 * pi * air.viscosity * diameter; };
  for (double x : {0.001, 0.01, 0.1, 1.0, 4.0, 10.0, 30.0, 1e3}) {
    const StepFriction friction = step_friction(stokes, 0.5, mass, step_for(stokes, 0.5, x));
    INFO("dt/tau " << x);
    CHECK(friction.mean == Approx(friction.initial).epsilon(1e-14));  // so w1 = w0 exp(-dt/tau)
    if (x <= 10.0) check_accurate(stokes, 0.5, x, std::exp(-x));
  }
  for (double x : stable_stiffness) check_stable(stokes, 0.5, x);
}

TEST_CASE("Step drag, Hoelzer-Sommerfeld law: Stokes, intermediate and Newton regimes", "[drag][step]") {
  for (const auto& body : bodies) {
    const FrictionLaw law(body.phi, body.phi_perp, air, body.voidfraction);
    const Law beta = [&](double s) { return law(s, diameter); };
    for (double re : {1e-3, 1.0, 30.0, 300.0, 3000.0, 1e4, 1e5}) {
      const double s0 = slip_at(re, body.voidfraction);
      INFO("phi " << body.phi << " phi_perp " << body.phi_perp << " eps " << body.voidfraction << " Re " << re);
      for (double x : accurate_stiffness)
        check_accurate(beta, s0, x, reference::slip_ratio(beta, mass, s0, step_for(beta, s0, x)));
      for (double x : stable_stiffness) check_stable(beta, s0, x);
    }
  }
}

TEST_CASE("Step drag as Re -> 0: the Stokes relaxation, no NaN", "[drag][step]") {
  const FrictionLaw law(0.8, 0.7, air, 1.0);
  const Law beta = [&](double s) { return law(s, diameter); };
  const double stokes = beta(0.0);
  for (double s0 : {1e-300, 1e-100, 1e-20, 1e-12}) {
    for (double x : {0.01, 1.0, 10.0, 1e6}) {
      const StepFriction friction = step_friction(beta, s0, mass, step_for(beta, s0, x));
      INFO("slip " << s0 << " dt/tau " << x);
      REQUIRE(std::isfinite(friction.mean));
      CHECK(friction.mean == Approx(stokes).epsilon(1e-5));
      CHECK(update(beta, s0, step_for(beta, s0, x)).ratio == Approx(std::exp(-x)).epsilon(1e-4).margin(1e-15));
    }
  }
}

TEST_CASE("Step drag at zero slip and zero time step: no force, no NaN", "[drag][step]") {
  const FrictionLaw law(0.8, 0.7, air, 0.6);
  const Law beta = [&](double s) { return law(s, diameter); };
  for (double dt : {0.0, 1e-5, 1.0, 1e6}) {
    const StepFriction friction = step_friction(beta, 0.0, mass, dt);
    INFO("dt " << dt);
    CHECK(friction.initial == beta(0.0));
    CHECK(friction.mean == beta(0.0));
    const double gain = friction.mean * exponential_update_factor(friction.mean, mass, dt);
    CHECK(std::isfinite(gain));
    CHECK(gain * 0.0 == 0.0);  // the force gain * slip
  }
  const StepFriction still = step_friction(beta, 3.0, mass, 0.0);
  CHECK(still.mean == still.initial);
}

TEST_CASE("Step drag at huge slip: finite, Newton-like, monotone", "[drag][step]") {
  for (const auto& body : bodies) {
    const FrictionLaw law(body.phi, body.phi_perp, air, body.voidfraction);
    const Law beta = [&](double s) { return law(s, diameter); };
    for (double s0 : {1e8, 1e15}) {
      INFO("phi " << body.phi << " eps " << body.voidfraction << " slip " << s0);
      for (double x : accurate_stiffness) check_accurate(beta, s0, x, 1.0 / (1.0 + x));
      for (double x : stable_stiffness) check_stable(beta, s0, x);
    }
  }
}

TEST_CASE("Step drag: the slip falls monotonically over a sequence of steps, for any dt", "[drag][step][stability]") {
  // A grain relaxing towards the air over 20 steps, as in the fix: each step's slip is the last
  // one's remainder, and it never overshoots (changes sign, beyond rounding) or grows.
  const FrictionLaw law(0.8, 0.7, air, 1.0);
  const Law beta = [&](double s) { return law(s, diameter); };
  for (double dt : {1e-5, 1e-3, 0.1, 10.0, 1e5}) {
    double slip = 20.0;
    for (int n = 0; n < 20; ++n) {
      const double next = slip * update(beta, slip, dt).ratio;
      INFO("dt " << dt << " step " << n << " slip " << slip << " -> " << next);
      REQUIRE(next >= -rounding * slip);
      REQUIRE(next <= slip);
      slip = std::abs(next);
    }
  }
}
