// SPDX-License-Identifier: GPL-3.0-or-later
#include "sorter/tracking/flight.h"

#include <cmath>
#include <stdexcept>

namespace sorter::tracking {

namespace {

bool all_finite(const FlightState& s) {
  return std::isfinite(s.t) && std::isfinite(s.x) && std::isfinite(s.y) && std::isfinite(s.z) &&
         std::isfinite(s.vx) && std::isfinite(s.vy) && std::isfinite(s.vz);
}

}  // namespace

void JetPlane::validate() const {
  if (!std::isfinite(x) || !std::isfinite(z) || !std::isfinite(dir_x) || !std::isfinite(dir_z)) {
    throw std::invalid_argument("the jets' plane needs a finite point and direction");
  }
  if (!(dir_z > 0.0)) throw std::invalid_argument("the jets must blow upwards (dir_z > 0)");
}

// The signed distance along the path is the quadratic a s^2 + b s + c with
//   a = dir_x g / 2,  b = dir_z vx - dir_x vz,  c = signed_distance(x0, z0).
// The roots are taken in the form that does not cancel (q = -(b + sign(b) sqrt(b^2 - 4ac)) / 2,
// roots q / a and c / q), so nearly vertical jets (a -> 0) lose no digits.
std::optional<FlightState> meet_jet_plane(const FlightState& start, const JetPlane& plane, double gravity) {
  if (!all_finite(start) || !std::isfinite(gravity)) return std::nullopt;
  const double a = 0.5 * plane.dir_x * gravity;
  const double b = plane.dir_z * start.vx - plane.dir_x * start.vz;
  const double c = plane.signed_distance(start.x, start.z);
  // The path is beyond the plane at s when a s^2 + b s + c > 0; the crossing wanted is the first
  // s >= 0 where it goes from before (< 0) to beyond, i.e. where the derivative 2 a s + b > 0.
  double s = -1.0;
  const auto consider = [&](double root) {
    if (root >= 0.0 && 2.0 * a * root + b > 0.0 && (s < 0.0 || root < s)) s = root;
  };
  if (a == 0.0) {
    if (b != 0.0) consider(-c / b);
  } else {
    const double discriminant = b * b - 4.0 * a * c;
    if (discriminant < 0.0) return std::nullopt;
    const double q = -0.5 * (b + std::copysign(std::sqrt(discriminant), b));
    consider(q / a);
    if (q != 0.0) consider(c / q);
  }
  if (!(s >= 0.0) || !std::isfinite(s)) return std::nullopt;
  FlightState at = start;
  at.t = start.t + s;
  at.x = start.x + start.vx * s;
  at.y = start.y + start.vy * s;
  at.z = start.z + start.vz * s - 0.5 * gravity * s * s;
  at.vz = start.vz - gravity * s;
  if (!all_finite(at)) return std::nullopt;
  return at;
}

void BeltFlight::validate() const {
  jets.validate();
  if (!std::isfinite(belt_end_x) || !std::isfinite(release_z)) {
    throw std::invalid_argument("the belt end and the release height must be finite");
  }
  if (!(gravity >= 0.0) || !std::isfinite(gravity)) throw std::invalid_argument("gravity must be finite and >= 0");
}

std::optional<FlightState> BeltFlight::meet_jets(double t, double x, double y, double vx, double vy) const {
  if (!(vx > 0.0) || !std::isfinite(vx) || !std::isfinite(vy) || !std::isfinite(t) || !std::isfinite(x) ||
      !std::isfinite(y)) {
    return std::nullopt;
  }
  const double to_belt_end = (belt_end_x - x) / vx;  // < 0 for a body seen beyond the belt end
  const FlightState release{t + to_belt_end, belt_end_x, y + vy * to_belt_end, release_z, vx, vy, 0.0};
  return meet_jet_plane(release, jets, gravity);
}

}  // namespace sorter::tracking
