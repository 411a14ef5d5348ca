// SPDX-License-Identifier: GPL-3.0-or-later
// One view of the bodies a rank owns, the same for multi-sphere clumps and plain spheres, so that
// every sorter fix reads positions, velocities and colours in one way (docs/liggghts-multisphere.md):
//  - a clump is a body of fix multisphere: its centre of mass, velocity and mass come from the body
//    data (the spheres' rmass is the whole body's mass, their mean is not the centre of mass);
//  - a sphere that belongs to no clump is a one-sphere body.
// The view is rebuilt by update(); between updates it is a snapshot. Velocities are full-step values
// when update() is called from end_of_step(), half-step values from post_force().
#ifndef LMP_SORTER_BODY_ACCESS_H
#define LMP_SORTER_BODY_ACCESS_H

#include <vector>

namespace LAMMPS_NS {

class LAMMPS;
class FixMultisphere;

struct BodyState {
  int tag;            // body tag of a clump (fix multisphere), atom tag of a plain sphere
  bool clump;         // true for a multi-sphere body; clump and sphere tags are separate numberings
  int ms_index;       // local index in fix multisphere's body data (add_external_force), -1 for a sphere
  int type;           // atom type of the body's spheres: the carrier of the colour class
  int mask;           // group bits common to all its spheres (a body is in a group if all spheres are)
  double mass;        // whole-body mass [kg]
  double x[3];        // centre of mass [m]
  double v[3];        // centre-of-mass velocity [m/s]
  double omega[3];    // angular velocity [1/s] (zero if the atom style has none)
  double lo[3];       // bounding box of its spheres: min over spheres of x_i - r_i [m]
  double hi[3];       // max over spheres of x_i + r_i [m]
};

class BodyAccess {
 public:
  explicit BodyAccess(LAMMPS *lmp);

  // Finds fix multisphere, if the scene has one. Call from the using fix's init().
  void init();

  // Rebuilds the view from the current atom and body data of this rank. Not collective.
  // With with_spheres false only the centres are gathered, which is cheaper for clumps: the
  // sphere lists and boxes stay empty, and a clump's mask holds only the group "all" bit (1).
  void update(bool with_spheres = true);

  int size() const { return static_cast<int>(bodies_.size()); }
  const BodyState &operator[](int i) const { return bodies_[i]; }
  const std::vector<BodyState> &bodies() const { return bodies_; }

  // Local atom indices (owned and ghost, each sphere once) of body i's spheres, [begin, end)
  // (after update(true)).
  const int *spheres_begin(int i) const { return sphere_index_.data() + sphere_offset_[i]; }
  const int *spheres_end(int i) const { return sphere_index_.data() + sphere_offset_[i + 1]; }

  // fix multisphere, or nullptr in a scene of plain spheres.
  FixMultisphere *multisphere() const { return multisphere_; }

 private:
  void add_clumps(bool with_spheres);
  void add_plain_spheres(bool with_spheres);

  LAMMPS *lmp_;
  FixMultisphere *multisphere_ = nullptr;
  std::vector<BodyState> bodies_;
  std::vector<int> sphere_offset_;  // size() + 1 entries into sphere_index_
  std::vector<int> sphere_index_;
};

// Colour classes (0 = accept/blue, 1 = reject/red; docs/protocol.md) from atom types. The keyword
// shared by all sorter fixes is `reject_types T1 [T2 ...]`: bodies of those atom types are class 1,
// all others class 0. Default: reject_types 2.
class ColourClasses {
 public:
  ColourClasses() : reject_{false, false, true} {}

  // If arg[iarg] is "reject_types", consumes it and the integer types after it (at least one, each
  // in 1..ntypes, stopping at the first word that is not an integer), and returns the index after
  // them; otherwise returns iarg. Errors name the fix style and the offending word.
  int parse(LAMMPS *lmp, const char *fix_style, int narg, char **arg, int iarg);

  int colour_class(int type) const {
    return type >= 0 && type < static_cast<int>(reject_.size()) && reject_[type] ? 1 : 0;
  }

 private:
  std::vector<bool> reject_;  // indexed by atom type
};

}  // namespace LAMMPS_NS

#endif
