// SPDX-License-Identifier: GPL-3.0-or-later
// The particle-fluid force of Pieper et al. (2018), eq. 9 to 12: Di Felice's voidage
// correction with the Hölzer-Sommerfeld drag coefficient for non-spherical particles, and
// the exponential update that keeps it stable when the drag relaxation time is shorter than
// the time step. Pure functions of plain numbers; no LIGGGHTS.
#ifndef SORTER_DRAG_LAW_H
#define SORTER_DRAG_LAW_H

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
/// w = u_f - u_p exactly as the linear drag ODE m dw/dt = -beta w does (beta frozen at the
/// slip at the start of the step): F = m w (1 - exp(-dt/tau)) / dt with tau = m / beta.
/// This is beta w for dt << tau and never more than m w / dt, so the slip decays monotonically
/// for every time step (no overshoot, no sign change). Returns the factor F / (beta w) =
/// relaxation_factor(beta dt / m).
double exponential_update_factor(double beta, double mass, double dt);

}  // namespace sorter::drag

#endif
