// SPDX-License-Identifier: GPL-3.0-or-later
#include "centroid_error.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace sorter::camera {

namespace {

// SplitMix64's output function (Steele, Lea, Flood 2014): a bijection of 64-bit words whose
// outputs for neighbouring inputs pass BigCrush, so hashing (seed, time, body) through it
// gives each detection its own independent draw without any generator state to share.
std::uint64_t mix(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// The top 53 bits as a double in (0, 1]: never 0, so the logarithm below stays finite.
double unit_interval(std::uint64_t bits) { return static_cast<double>((bits >> 11) + 1) * 0x1.0p-53; }

}  // namespace

CentroidError::CentroidError(double sd, std::uint64_t seed) : sd_(sd), seed_(seed) {
  if (!(std::isfinite(sd) && sd >= 0.0)) {
    throw std::invalid_argument("centroid error: the standard deviation must be finite and >= 0, got " +
                                std::to_string(sd));
  }
}

std::array<double, 2> CentroidError::offset(double time, std::int64_t body) const {
  constexpr double latest_time = 9.0e9;  // [s]: its nanoseconds still fit an int64
  if (!(std::abs(time) <= latest_time)) {
    throw std::invalid_argument("centroid error: frame time " + std::to_string(time) + " s is not finite or beyond 9e9 s");
  }
  if (sd_ == 0.0) return {0.0, 0.0};
  const auto nanoseconds = static_cast<std::uint64_t>(std::llround(time * 1.0e9));
  const std::uint64_t key = mix(mix(mix(seed_) ^ nanoseconds) ^ static_cast<std::uint64_t>(body));
  // Box-Muller: two uniforms give exactly the two independent normals a detection needs.
  const double radius = sd_ * std::sqrt(-2.0 * std::log(unit_interval(mix(key + 1))));
  const double angle = 2.0 * M_PI * unit_interval(mix(key + 2));
  return {radius * std::cos(angle), radius * std::sin(angle)};
}

}  // namespace sorter::camera
