// SPDX-License-Identifier: GPL-3.0-or-later
#include "drag_law.h"

#include <cmath>

namespace sorter::drag {

namespace {
constexpr double pi = 3.14159265358979323846;
}

std::string validate(const Shape& shape) {
  if (!(shape.diameter > 0.0) || !std::isfinite(shape.diameter)) return "the diameter must be a positive number";
  if (!(shape.sphericity > 0.0 && shape.sphericity <= 1.0)) return "the sphericity must lie in (0, 1]";
  if (!(shape.crosswise_sphericity > 0.0) || !std::isfinite(shape.crosswise_sphericity))
    return "the crosswise sphericity must be a positive number";
  return {};
}

double reynolds(double slip_speed, const Shape& shape, const Fluid& fluid, double voidfraction) {
  return voidfraction * fluid.density * shape.diameter * slip_speed / fluid.viscosity;
}

double chi(double re) {
  if (!(re > 0.0)) return 3.7;  // exp(-(1.5 - log10 Re)^2 / 2) -> 0 as Re -> 0
  const double s = 1.5 - std::log10(re);
  return 3.7 - 0.65 * std::exp(-0.5 * s * s);
}

double newton_term(double sphericity, double crosswise_sphericity) {
  return 0.42 * std::pow(10.0, 0.4 * std::pow(-std::log10(sphericity), 0.2)) / crosswise_sphericity;
}

double drag_coefficient(double re, double sphericity, double crosswise_sphericity) {
  return 8.0 / (re * std::sqrt(crosswise_sphericity)) + 16.0 / (re * std::sqrt(sphericity)) +
         3.0 / (std::sqrt(re) * std::pow(sphericity, 0.75)) + newton_term(sphericity, crosswise_sphericity);
}

FrictionLaw::FrictionLaw(double sphericity, double crosswise_sphericity, const Fluid& fluid, double voidfraction)
    : fluid_(fluid),
      voidfraction_(voidfraction),
      nu_eps_(fluid.viscosity / (voidfraction * fluid.density)),
      viscous_(8.0 / std::sqrt(crosswise_sphericity) + 16.0 / std::sqrt(sphericity)),
      intermediate_(3.0 / std::pow(sphericity, 0.75)),
      newton_(newton_term(sphericity, crosswise_sphericity)) {}

double FrictionLaw::operator()(double slip_speed, double diameter) const {
  // Re / |w| = eps rho d / mu, so C_D |w| = (8/sqrt(phi_perp) + 16/sqrt(phi)) nu_eps / d
  //   + 3 phi^(-3/4) sqrt(nu_eps |w| / d) + newton |w|: finite at zero slip.
  const double cd_times_slip =
      viscous_ * nu_eps_ / diameter + intermediate_ * std::sqrt(nu_eps_ * slip_speed / diameter) + newton_ * slip_speed;
  const double area = 0.25 * pi * diameter * diameter;
  double voidage = 1.0;  // eps^(1 - chi), 1 in clear fluid
  if (voidfraction_ != 1.0) {
    const double re = voidfraction_ * fluid_.density * diameter * slip_speed / fluid_.viscosity;
    voidage = std::pow(voidfraction_, 1.0 - chi(re));
  }
  return 0.5 * fluid_.density * cd_times_slip * area * voidage;
}

double friction_coefficient(double slip_speed, const Shape& shape, const Fluid& fluid, double voidfraction) {
  return FrictionLaw(shape.sphericity, shape.crosswise_sphericity, fluid, voidfraction)(slip_speed, shape.diameter);
}

double relaxation_factor(double x) {
  if (x < 1e-4) return 1.0 - x / 2.0 + x * x / 6.0 - x * x * x / 24.0;  // series; error below x^4/120
  return -std::expm1(-x) / x;
}

double exponential_update_factor(double beta, double mass, double dt) {
  return relaxation_factor(beta * dt / mass);
}

}  // namespace sorter::drag
