// SPDX-License-Identifier: GPL-3.0-or-later
// Reading back the CSV of fix sorter/crossings, e.g. for the line-scan speed v_pr: the mean
// belt-end velocity of all particles in a preliminary run without separation
// (doc/fix_sorter_predict.md).
#ifndef LMP_SORTER_CROSSINGS_FILE_H
#define LMP_SORTER_CROSSINGS_FILE_H

#include <stdexcept>
#include <string>

namespace LAMMPS_NS {

// An unreadable or malformed file; the message names the file and line and what was expected.
class CrossingsFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct BeltEndSpeed {
  double mean_vx;  // mean x velocity at the first forward crossing of each body [m/s]
  long bodies;     // bodies that crossed
};

// The mean vx over bodies of their first forward (+x) crossing of the plane x = plane_x
// (within 1e-9) in a sorter/crossings CSV file. Throws CrossingsFileError if the file cannot be
// read, is malformed, or holds no such crossing.
BeltEndSpeed mean_crossing_speed(const std::string &path, double plane_x);

}  // namespace LAMMPS_NS

#endif
