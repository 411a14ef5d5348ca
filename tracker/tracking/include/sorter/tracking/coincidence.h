// SPDX-License-Identifier: GPL-3.0-or-later
// Coincident detections: one body reported more than once at (nearly) the same centre.
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

#include "sorter/tracking/kalman_filter.h"

namespace sorter::tracking {

/// Keeps one detection of every group that lies within `distance` of each other: copies of one
/// point, which no two distinct bodies can be (their centres are a diameter apart). Kept, every
/// copy would gate with every track born from the others, so that 1000 copies of one point made
/// one cluster of 10^6 pairs that took the assignment seconds.
///
/// The detections are visited in (x, row) order; each one is dropped if a kept one lies within
/// `distance` of it, else kept. So the first of identical detections is kept, and a kept
/// detection lies more than `distance` from every other kept one. Each detection looks back only
/// at the kept ones within `distance` along x: copies of one point cost one comparison each.
class CoincidenceMerger {
public:
  /// Throws std::invalid_argument unless distance is finite and >= 0.
  explicit CoincidenceMerger(double distance);

  double distance() const noexcept { return distance_; }
  /// The indices of the detections to keep, ascending. Throws std::invalid_argument for a
  /// position that is not finite. Buffers are reused between calls.
  const std::vector<int>& keep(const std::vector<Position>& positions);
  /// After keep(): the distances computed, a measure of the work.
  std::size_t comparisons() const noexcept { return comparisons_; }

private:
  double distance_;
  std::vector<std::pair<double, int>> by_x_, kept_by_x_;  ///< (x, row)
  std::vector<char> is_kept_;
  std::vector<int> kept_;
  std::size_t comparisons_ = 0;
};

}  // namespace sorter::tracking
