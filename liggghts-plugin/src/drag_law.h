// SPDX-License-Identifier: GPL-3.0-or-later
// The particle-fluid force of Pieper et al. (2018), eq. 9 to 12: Di Felice's voidage
// correction with the Hölzer-Sommerfeld drag coefficient for non-spherical particles, and
// its integration over a time step: the friction coefficient averaged along the exact slip
// history and the exponential update, stable and accurate also when the drag relaxation time
// is shorter than the time step. Pure functions of plain numbers; no LIGGGHTS.
#ifndef SORTER_DRAG_LAW_H
#define SORTER_DRAG_LAW_H

#include <algorithm>
#include <cmath>
#include <string>

namespace sorter::drag {

struct Fluid {
  double density;    // rho_f [kg/m3]
  double viscosity;  // mu_f [kg/(m s)]
};

/// Air as in the paper (section 3.3): 1.225 kg/m3, 1.7894e-5 kg/(m s), 293.15 K.
constexpr Fluid air{1.225, 1.7894e-5};

struct Shape {
  double diameter;              // d_p, volume-equivalent diameter [m]
  double sphericity;            // phi: surface of the volume-equivalent sphere / particle surface, (0, 1]
  double crosswise_sphericity;  // phi_perp: cross-section of that sphere / projected area, > 0
};

/// An empty string if the shape is usable, else what is wrong with it.
std::string validate(const Shape& shape);

/// Eq. 10: Re = eps rho d |u_f - u_p| / mu.
double reynolds(double slip_speed, const Shape& shape, const Fluid& fluid, double voidfraction);

/// Eq. 11 with the base-10 logarithm: chi = 3.7 - 0.65 exp(-(1.5 - log10 Re)^2 / 2).
/// Re -> 0 (and Re = 0) gives the limit 3.7.
double chi(double re);

/// The Re-independent (Newton) term of eq. 12: 0.42 * 10^(0.4 (-log10 phi)^0.2) / phi_perp.
double newton_term(double sphericity, double crosswise_sphericity);

/// Eq. 12, Hölzer-Sommerfeld: C_D = 8/(Re sqrt(phi_perp)) + 16/(Re sqrt(phi)) + 3/(sqrt(Re) phi^(3/4))
/// + newton_term. Needs Re > 0 (C_D diverges as 1/Re; use friction_coefficient for the force).
double drag_coefficient(double re, double sphericity, double crosswise_sphericity);

/// The friction coefficient beta [kg/s] of eq. 9 written as F = beta (u_f - u_p):
///   beta = 1/2 rho_f C_D |u_f - u_p| A eps^(1 - chi),  A = pi d^2 / 4,
/// with C_D |u_f - u_p| expanded term by term so that it stays finite at zero slip:
/// beta(0) is the Stokes limit (3 pi mu d for a sphere in clear fluid).
double friction_coefficient(double slip_speed, const Shape& shape, const Fluid& fluid, double voidfraction);

/// beta(slip, d) of friction_coefficient for one shape (phi, phi_perp) in one fluid, with the
/// shape's constants (the Newton term needs three transcendental calls) worked out once.
class FrictionLaw {
 public:
  FrictionLaw(double sphericity, double crosswise_sphericity, const Fluid& fluid, double voidfraction);
  /// beta [kg/s] for the slip speed |u_f - u_p| and the volume-equivalent diameter d.
  double operator()(double slip_speed, double diameter) const;

 private:
  Fluid fluid_;
  double voidfraction_;
  double nu_eps_;         // mu / (eps rho)
  double viscous_;        // 8/sqrt(phi_perp) + 16/sqrt(phi)
  double intermediate_;   // 3 / phi^(3/4)
  double newton_;         // newton_term(phi, phi_perp)
};

/// (1 - exp(-x)) / x for x >= 0, accurate also for small x (1 at x = 0).
double relaxation_factor(double x);

/// The constant force that, acting on a body of mass m over dt, changes its slip
/// w = u_f - u_p exactly as the drag ODE m dw/dt = -beta w does for a beta constant over the
/// step: F = m w (1 - exp(-dt/tau)) / dt with tau = m / beta. This is beta w for dt << tau and
/// never more than m w / dt, so the slip decays monotonically for every time step (no
/// overshoot, no sign change). With beta the step's mean friction (step_friction) the update is
/// that of the slip-dependent drag. Returns the factor F / (beta w) = relaxation_factor(beta dt / m).
double exponential_update_factor(double beta, double mass, double dt);

/// The friction coefficient of one step: at the slip of its start, and averaged over the step.
struct StepFriction {
  double initial;  // beta(|w0|) [kg/s]; initial dt / m is the step's stiffness dt / tau
  double mean;     // (1/dt) times the integral of beta(|w(t)|) over the step [kg/s]
};

/// Integrates the drag over one step of length dt with the air velocity frozen: the slip w then
/// keeps its direction and its magnitude s obeys m ds/dt = -beta(s) s, so that
///   ln(s(dt) / s(0)) = -(dt / m) mean
/// holds exactly, and the exponential update with beta = mean gives the exact slip after the step
/// and the exact velocity change. The integral is taken along ln s with classic Runge-Kutta
/// (fourth order): every stage lowers ln s, so the slip falls monotonically and stays positive,
/// and the mean is a weighted mean of beta on [0, s(0)], for every dt. A beta that does not
/// depend on s (Stokes) comes out exact; the substeps lengthen geometrically as the Newton
/// regime's relaxation time grows with the falling slip (tau ~ 1/s). Up to dt/tau = 0.01 the
/// midpoint rule, beta at s(0) exp(-dt/2tau), is enough (relative error about 0.2 (dt/tau)^2).
/// beta(s) [kg/s] must be positive and finite for s in [0, slip_speed].
template <typename Friction>
StepFriction step_friction(const Friction& beta, double slip_speed, double mass, double dt) {
  constexpr double midpoint_stiffness = 0.01;  // above: Runge-Kutta substeps
  constexpr double substep_stiffness = 0.5;    // Newton-regime dt/tau of a substep
  constexpr int max_substeps = 16;             // enough up to dt/tau = 656; beyond, longer substeps
  const double initial = beta(slip_speed);
  const double stiffness = initial * dt / mass;
  if (!(slip_speed > 0.0) || !(stiffness > 0.0) || !std::isfinite(stiffness)) return {initial, initial};
  // The midpoint's slip s(0) exp(-x/2) to x^3/48, without the exponential's cost.
  if (stiffness <= midpoint_stiffness)
    return {initial, beta(slip_speed * (1.0 - 0.5 * stiffness + 0.125 * stiffness * stiffness))};

  // Substeps h, h g, h g^2, ... with g^n = 1 + dt/tau: in the Newton regime each one is a relaxation
  // by the same factor 1/g of the slip.
  const double needed = std::ceil(std::log1p(stiffness) / std::log1p(substep_stiffness));
  const int substeps = static_cast<int>(std::min<double>(max_substeps, needed));
  const double growth = std::pow(1.0 + stiffness, 1.0 / substeps);
  const auto rate = [&](double log_ratio) { return beta(slip_speed * std::exp(log_ratio)) / mass; };
  double log_ratio = 0.0;  // ln(s / s(0))
  double elapsed = 0.0;
  double h = dt * (growth - 1.0) / stiffness;
  for (int i = 0; i < substeps; ++i, elapsed += h, h *= growth) {
    if (i + 1 == substeps) h = dt - elapsed;
    const double k1 = i == 0 ? initial / mass : rate(log_ratio);
    const double k2 = rate(log_ratio - 0.5 * h * k1);
    const double k3 = rate(log_ratio - 0.5 * h * k2);
    const double k4 = rate(log_ratio - h * k3);
    log_ratio -= h * (k1 + 2.0 * (k2 + k3) + k4) / 6.0;
  }
  return {initial, -log_ratio * mass / dt};
}

}  // namespace sorter::drag

#endif
