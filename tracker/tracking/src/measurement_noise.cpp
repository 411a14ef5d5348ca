// SPDX-License-Identifier: GPL-3.0-or-later
#include "sorter/tracking/measurement_noise.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sorter::tracking {

namespace {

// The median of |N(0, 1)|: median(|e|) / 0.6745 estimates sigma for normal e.
constexpr double normal_median_absolute = 0.6744897501960817;
// A spacing ratio beyond this leaves the difference to the velocity error of the long gap.
constexpr double max_spacing_ratio = 100.0;

}  // namespace

MeasurementNoiseEstimator::MeasurementNoiseEstimator(MeasurementNoiseParameters parameters)
    : parameters_(parameters), sigma_(parameters.prior_sigma) {
  const auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
  if (!positive(parameters_.prior_sigma) || !positive(parameters_.floor_sigma)) {
    throw std::invalid_argument("measurement noise: prior and floor sigma must be finite and > 0");
  }
  if (parameters_.window < 1 || parameters_.min_samples < 1 || parameters_.refresh_every < 1) {
    throw std::invalid_argument("measurement noise: window, min samples and refresh interval must be >= 1");
  }
  if (!(parameters_.refresh_share >= 0.0 && parameters_.refresh_share <= 1.0)) {
    throw std::invalid_argument("measurement noise: the refresh share must lie in [0, 1]");
  }
  recent_.resize(static_cast<std::size_t>(parameters_.window));
  sigma_ = std::max(parameters_.prior_sigma, parameters_.floor_sigma);
}

bool MeasurementNoiseEstimator::add(const TimedPosition& first, const TimedPosition& second,
                                    const TimedPosition& third) {
  const double dt_first = second.t - first.t;
  const double dt_second = third.t - second.t;
  if (!(dt_first > 0.0) || !(dt_second > 0.0)) return false;
  const double r = dt_second / dt_first;
  if (!(r <= max_spacing_ratio) || !(r >= 1.0 / max_spacing_ratio)) return false;
  const Position e = (third.z - second.z) - r * (second.z - first.z);
  if (!e.allFinite()) return false;
  const double scale = std::sqrt(1.0 + (1.0 + r) * (1.0 + r) + r * r);
  push(std::fabs(e.x()) / scale);
  push(std::fabs(e.y()) / scale);
  return true;
}

void MeasurementNoiseEstimator::push(double normalised) {
  recent_[next_] = normalised;
  next_ = (next_ + 1) % recent_.size();
  filled_ = std::min(filled_ + 1, recent_.size());
  ++samples_;
  ++since_refresh_;
}

bool MeasurementNoiseEstimator::refresh() {
  const double due = std::max(static_cast<double>(parameters_.refresh_every),
                              parameters_.refresh_share * static_cast<double>(filled_));
  if (samples_ < parameters_.min_samples || static_cast<double>(since_refresh_) < due) return false;
  since_refresh_ = 0;
  scratch_.assign(recent_.begin(), recent_.begin() + static_cast<std::ptrdiff_t>(filled_));
  const auto middle = scratch_.begin() + static_cast<std::ptrdiff_t>(filled_ / 2);
  std::nth_element(scratch_.begin(), middle, scratch_.end());
  const double before = sigma_;
  sigma_ = std::max(*middle / normal_median_absolute, parameters_.floor_sigma);
  return sigma_ != before;
}

}  // namespace sorter::tracking
