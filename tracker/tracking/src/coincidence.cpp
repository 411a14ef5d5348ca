// SPDX-License-Identifier: GPL-3.0-or-later
#include "sorter/tracking/coincidence.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace sorter::tracking {

CoincidenceMerger::CoincidenceMerger(double distance) : distance_(distance) {
  if (!(distance_ >= 0.0) || !std::isfinite(distance_)) {
    throw std::invalid_argument("coincidence distance must be finite and >= 0");
  }
}

const std::vector<int>& CoincidenceMerger::keep(const std::vector<Position>& positions) {
  const int count = static_cast<int>(positions.size());
  by_x_.resize(count);
  for (int row = 0; row < count; ++row) {
    // A NaN would break the sort's ordering; the tracker never passes one.
    if (!positions[row].allFinite()) {
      throw std::invalid_argument("coincidence: detection " + std::to_string(row) + " is not finite");
    }
    by_x_[row] = {positions[row].x(), row};
  }
  std::sort(by_x_.begin(), by_x_.end());  // by x, then by row: the first of identical copies leads
  const double squared_distance = distance_ * distance_;
  kept_by_x_.clear();
  is_kept_.assign(count, 0);
  comparisons_ = 0;
  for (const auto& [x, row] : by_x_) {
    bool coincident = false;
    // Kept detections come in x order: walk back while they are within the distance along x.
    for (auto k = kept_by_x_.rbegin(); k != kept_by_x_.rend() && k->first >= x - distance_; ++k) {
      ++comparisons_;
      if ((positions[k->second] - positions[row]).squaredNorm() <= squared_distance) {
        coincident = true;
        break;
      }
    }
    if (!coincident) {
      kept_by_x_.emplace_back(x, row);
      is_kept_[row] = 1;
    }
  }
  kept_.clear();
  for (int row = 0; row < count; ++row) {
    if (is_kept_[row]) kept_.push_back(row);
  }
  return kept_;
}

}  // namespace sorter::tracking
