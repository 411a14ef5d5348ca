// SPDX-License-Identifier: GPL-3.0-or-later
// A camera's centroid error: independent normal errors on x and y of each detection, as a
// function of (seed, frame time, body) alone. The same body at the same time thus gets the
// same error whichever MPI rank owns it and whichever run takes the frame: a ground truth and
// the sorting runs continued from one fork see one camera, and a slower camera's frames are
// those of a faster one at its times. No LIGGGHTS.
#ifndef SORTER_CENTROID_ERROR_H
#define SORTER_CENTROID_ERROR_H

#include <array>
#include <cstdint>

namespace sorter::camera {

class CentroidError {
 public:
  /// `sd` is the standard deviation on each axis [length]; 0 gives exact centroids.
  /// Throws std::invalid_argument unless sd is finite and >= 0.
  CentroidError(double sd, std::uint64_t seed);

  /// The error (dx, dy) of the detection of `body` in the frame taken at `time` [s], which
  /// counts to the nanosecond (frame files print times so). Throws std::invalid_argument for a
  /// time that is not finite or beyond 9e9 s.
  std::array<double, 2> offset(double time, std::int64_t body) const;

 private:
  double sd_;
  std::uint64_t seed_;
};

}  // namespace sorter::camera

#endif
