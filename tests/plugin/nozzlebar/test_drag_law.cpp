// SPDX-License-Identifier: GPL-3.0-or-later
// Reference values are eq. 9 to 12 of Pieper et al. (2018) evaluated independently of this
// code (by hand where the numbers are round, otherwise with a separate Python evaluation of the
// printed formulas), the Stokes law, and the Clift-Gauvin fit of the standard drag curve.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "drag_law.h"

using namespace sorter::drag;

namespace {
constexpr double pi = 3.14159265358979323846;
}

TEST_CASE("Hoelzer-Sommerfeld C_D for a sphere reduces to 24/Re + 3/sqrt(Re) + 0.42", "[drag]") {
  CHECK(drag_coefficient(1.0, 1.0, 1.0) == Approx(27.42).epsilon(1e-14));
  CHECK(drag_coefficient(100.0, 1.0, 1.0) == Approx(0.96).epsilon(1e-14));
  CHECK(drag_coefficient(1e4, 1.0, 1.0) == Approx(0.4524).epsilon(1e-14));
  CHECK(drag_coefficient(1e-3, 1.0, 1.0) == Approx(24000.0 + 3.0 / std::sqrt(1e-3) + 0.42).epsilon(1e-14));
}

TEST_CASE("The Newton term is 0.42 * 10^(0.4 (-log10 phi)^0.2) / phi_perp, base-10 logarithms", "[drag]") {
  // phi = 0.1: -log10 phi = 1, so the term is 0.42 * 10^0.4 / phi_perp (10^0.4 = 2.5118864315).
  CHECK(newton_term(0.1, 0.5) == Approx(0.42 * 2.5118864315095801 / 0.5).epsilon(1e-13));
  CHECK(newton_term(0.1, 1.0) == Approx(1.0549923012340236).epsilon(1e-13));
  CHECK(newton_term(1.0, 0.8) == Approx(0.42 / 0.8).epsilon(1e-14));
  // A natural logarithm would give 0.42 * 10^(0.4 * 2.302585^0.2) = 1.2470...
  CHECK(newton_term(0.1, 1.0) != Approx(1.24698).epsilon(1e-4));
}

TEST_CASE("C_D of non-spherical particles from Re 1e-3 to 1e5", "[drag]") {
  struct Case {
    double re, phi, phi_perp, expected;
  };
  // Independent evaluation of eq. 12.
  const Case cases[] = {
      {1e-3, 0.8, 0.7, 27563.592796947247}, {1e-3, 0.6, 1.2, 28098.72841466724}, {1e-3, 0.1, 0.5, 62445.74486929297},
      {1.0, 0.8, 0.7, 32.06584741062276},   {1.0, 0.6, 1.2, 33.05135460359271},  {1.0, 0.1, 0.5, 80.89037541985735},
      {100.0, 0.8, 0.7, 1.6981005125103081}, {100.0, 0.6, 1.2, 1.4115619609790908}, {100.0, 0.1, 0.5, 4.416110088655882},
      {1e5, 1.0, 1.0, 0.4297268329805051},  {1e5, 0.8, 0.7, 1.0804333017734884}, {1e5, 0.6, 1.2, 0.7061126836553434},
      {1e5, 0.1, 0.5, 2.163952086279832},
  };
  for (const auto& c : cases) {
    INFO("Re " << c.re << " phi " << c.phi << " phi_perp " << c.phi_perp);
    CHECK(drag_coefficient(c.re, c.phi, c.phi_perp) == Approx(c.expected).epsilon(1e-12));
  }
}

TEST_CASE("chi uses log10: 3.05 at Re = 10^1.5, 3.7 - 0.65/e one decade and a half (sqrt 2) away", "[drag]") {
  CHECK(chi(std::pow(10.0, 1.5)) == Approx(3.05).epsilon(1e-14));
  CHECK(chi(std::pow(10.0, 1.5 + std::sqrt(2.0))) == Approx(3.7 - 0.65 / std::exp(1.0)).epsilon(1e-13));
  CHECK(chi(std::pow(10.0, 1.5 - std::sqrt(2.0))) == Approx(3.7 - 0.65 / std::exp(1.0)).epsilon(1e-13));
  CHECK(chi(1.0) == Approx(3.488975896217073).epsilon(1e-13));
  CHECK(chi(1e5) == Approx(3.698578130773181).epsilon(1e-13));
  CHECK(chi(0.0) == 3.7);
  CHECK(chi(1e-300) == Approx(3.7).epsilon(1e-15));
}

TEST_CASE("Friction coefficient beta of eq. 9 against independent values", "[drag]") {
  const double d = 0.004;
  // Sphere at Re = 100 (slip 0.365184 m/s in air): beta = rho/2 C_D w pi d^2/4.
  CHECK(friction_coefficient(0.365184, {d, 1.0, 1.0}, air, 1.0) == Approx(2.698353061846282e-06).epsilon(1e-9));
  CHECK(friction_coefficient(20.0, {d, 0.8, 0.7}, air, 1.0) == Approx(0.00017269984599482038).epsilon(1e-12));
  // With a void fraction 0.6 the Di Felice factor eps^(1 - chi) enters (Re = 821.5).
  CHECK(friction_coefficient(5.0, {d, 0.6, 1.2}, air, 0.6) == Approx(0.00011898347513447013).epsilon(1e-12));
  // The same through C_D: a second route through the formulas.
  const Shape s{d, 0.6, 1.2};
  const double w = 5.0;
  const double re = reynolds(w, s, air, 0.6);
  CHECK(friction_coefficient(w, s, air, 0.6) ==
        Approx(0.5 * air.density * drag_coefficient(re, 0.6, 1.2) * w * pi * d * d / 4 * std::pow(0.6, 1 - chi(re)))
            .epsilon(1e-12));
}

TEST_CASE("Stokes limit: beta stays finite as Re -> 0 and equals 3 pi mu d for a sphere", "[drag]") {
  const double d = 0.003;
  const double stokes = 3.0 * pi * air.viscosity * d;
  CHECK(friction_coefficient(0.0, {d, 1.0, 1.0}, air, 1.0) == Approx(stokes).epsilon(1e-14));
  // Approach: C_D w = 24 nu/d (1 + sqrt(Re)/8 + 0.0175 Re), so at Re 1e-8 the excess is 1.25e-5.
  for (double re : {1e-3, 1e-6, 1e-8, 1e-12}) {
    const double w = re * air.viscosity / (air.density * d);
    const double ratio = friction_coefficient(w, {d, 1.0, 1.0}, air, 1.0) / stokes;
    INFO("Re " << re);
    CHECK(ratio == Approx(1.0 + std::sqrt(re) / 8.0 + 0.0175 * re).epsilon(1e-12));
    CHECK(std::isfinite(ratio));
  }
  // Non-spherical: beta(0) = rho/2 (8/sqrt(phi_perp) + 16/sqrt(phi)) nu/d pi d^2/4.
  const double phi = 0.7, phi_perp = 0.9;
  CHECK(friction_coefficient(0.0, {d, phi, phi_perp}, air, 1.0) ==
        Approx(pi * air.viscosity * d / 8.0 * (8.0 / std::sqrt(phi_perp) + 16.0 / std::sqrt(phi))).epsilon(1e-14));
  // With void fraction eps: eps^(1-3.7) and nu/eps: 3 pi mu d eps^-3.7.
  CHECK(friction_coefficient(0.0, {d, 1.0, 1.0}, air, 0.5) == Approx(stokes * std::pow(0.5, -3.7)).epsilon(1e-13));
}

TEST_CASE("Sphere C_D follows the standard drag curve (Clift-Gauvin fit) within the correlation's accuracy", "[drag]") {
  // Clift & Gauvin (1970): C_D = 24/Re (1 + 0.15 Re^0.687) + 0.42 / (1 + 42500 Re^-1.16), within a few
  // per cent of the measured curve up to Re 3e5. Hoelzer-Sommerfeld fitted non-spherical data;
  // for spheres they deviate by up to 16 % (at Re ~ 1000), so this checks shape and regime.
  for (double re : {1e-3, 1e-2, 0.1, 1.0, 10.0, 100.0, 1e3, 1e4, 1e5}) {
    const double standard = 24.0 / re * (1.0 + 0.15 * std::pow(re, 0.687)) + 0.42 / (1.0 + 42500.0 * std::pow(re, -1.16));
    INFO("Re " << re);
    CHECK(drag_coefficient(re, 1.0, 1.0) / standard == Approx(1.0).margin(0.17));
    if (re <= 1.0) CHECK(drag_coefficient(re, 1.0, 1.0) / standard == Approx(1.0).margin(0.011));
  }
}

TEST_CASE("No NaN: zero slip, huge slip, extreme shapes", "[drag]") {
  for (double w : {0.0, 1e-300, 1e-12, 1.0, 440.0, 1e8}) {
    for (double phi : {1.0, 0.5, 0.05}) {
      const double beta = friction_coefficient(w, {0.002, phi, 0.5}, air, 1.0);
      INFO("w " << w << " phi " << phi);
      CHECK(std::isfinite(beta));
      CHECK(beta > 0.0);
    }
  }
}

TEST_CASE("Shape validation names the bad parameter", "[drag]") {
  CHECK(validate({0.004, 0.8, 0.7}).empty());
  CHECK(validate({0.004, 1.0, 1.3}).empty());
  CHECK_THAT(validate({0.0, 0.8, 0.7}), Catch::Contains("diameter"));
  CHECK_THAT(validate({0.004, 1.2, 0.7}), Catch::Contains("sphericity must lie in (0, 1]"));
  CHECK_THAT(validate({0.004, 0.0, 0.7}), Catch::Contains("sphericity"));
  CHECK_THAT(validate({0.004, 0.8, -1.0}), Catch::Contains("crosswise"));
  CHECK_THAT(validate({0.004, std::nan(""), 0.7}), Catch::Contains("sphericity"));
}

TEST_CASE("Relaxation factor (1 - exp(-x))/x", "[drag]") {
  CHECK(relaxation_factor(0.0) == 1.0);
  CHECK(relaxation_factor(1.0) == Approx(1.0 - std::exp(-1.0)).epsilon(1e-15));
  CHECK(relaxation_factor(1e-5) == Approx(1.0 - 0.5e-5 + 1e-10 / 6.0 - 1e-15 / 24.0).epsilon(1e-15));
  CHECK(relaxation_factor(0.99e-4) == Approx(-std::expm1(-0.99e-4) / 0.99e-4).epsilon(1e-15));
  CHECK(relaxation_factor(1e6) == Approx(1e-6).epsilon(1e-12));
}

TEST_CASE("Exponential update: slip decays by exp(-dt/tau) per step for any dt, never overshoots", "[drag][stability]") {
  const double mass = 2.7e-5;  // a 50 g / 1840 peppercorn
  const double beta = 1.0e-4;  // tau = 0.27 s
  for (double dt : {1e-6, 1e-3, 0.27, 2.7, 270.0, 2.7e5}) {
    // The update w_new = w - F dt / m with F = beta w factor.
    double w = 1.0;
    for (int n = 0; n < 10; ++n) w -= beta * w * exponential_update_factor(beta, mass, dt) * dt / mass;
    INFO("dt / tau " << dt * beta / mass);
    CHECK(w >= 0.0);
    CHECK(w == Approx(std::exp(-10.0 * dt * beta / mass)).epsilon(1e-9).margin(1e-12));
  }
  // An explicit update (factor 1) would change sign and grow for dt > 2 tau: the test can fail.
  double w_explicit = 1.0;
  for (int n = 0; n < 10; ++n) w_explicit -= beta * w_explicit * 2.7 / mass;
  CHECK(std::abs(w_explicit) > 1.0);
}
