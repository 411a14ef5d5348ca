// SPDX-License-Identifier: GPL-3.0-or-later
// The steady jet of one valve on a regular grid of cubes (the file format agreed with the
// OpenFOAM export: docs/jet-field-format.md), and a bar of identical valves
// placed side by side that samples the combined field of the open ones. No LIGGGHTS.
#ifndef SORTER_JET_FIELD_H
#define SORTER_JET_FIELD_H

#include <array>
#include <string>
#include <string_view>
#include <vector>

namespace sorter::jet {

using Vec3 = std::array<double, 3>;

/// The header of a jet field file: the box, in the valve's local frame (a, b, s).
struct FieldGeometry {
  std::string source;            // file name (for messages)
  double spacing = 0.0;          // cube edge h [m]
  Vec3 origin{};                 // lower corner of cube (0,0,0) [m]
  std::array<int, 3> size{};     // cubes along a, b, s
  long cells = 0;                // data lines that follow the header
};

/// One valve's field: a velocity per cube, zero where the file lists none.
class JetField {
 public:
  /// Reads the whole file. Throws sorter::exchange::FormatError ("FILE:LINE: ...") on bad
  /// content and std::runtime_error if the file cannot be read.
  static JetField read(const std::string& path);
  /// Reads only the header (the box), for a scene that may never open a valve.
  static FieldGeometry read_geometry(const std::string& path);
  /// Parses text; `source` names it in messages.
  static JetField parse(std::string_view text, const std::string& source);

  const FieldGeometry& geometry() const noexcept { return geometry_; }

  /// The velocity [m/s] in the local frame of the cube that contains the local point p, or
  /// nullptr if p lies outside the box.
  const Vec3* at(const Vec3& p) const noexcept;

 private:
  FieldGeometry geometry_;
  std::vector<Vec3> velocity_;  // i fastest, then j, then k
};

/// How the fields of two open valves combine where their boxes overlap.
enum class Overlap {
  sum,      // superpose the velocities
  largest,  // take the velocity of larger magnitude
};

/// Where the valves sit. Valve v's local origin is origin + (v + 1/2) pitch axis: valve v
/// covers the strip [v pitch, (v + 1) pitch) of the bar measured along axis from origin.
struct BarPlacement {
  Vec3 origin{};     // start of the bar [m]
  Vec3 axis{};       // unit vector along the bar (local a)
  Vec3 direction{};  // unit jet direction (local s); local b = s x a
  double pitch = 0.0;
  int valves = 0;
  Overlap overlap = Overlap::sum;
};

/// A sphere of a body, in global coordinates.
struct Sphere {
  Vec3 centre;
  double radius;
};

/// What a body sees of the bar.
struct BodySample {
  bool in_field = false;  // some of the body (or its centre of mass) lies inside a valve's box
  int cells = 0;          // field cubes averaged; 0: the field at the centre of mass (or no valve near: still air)
  Vec3 velocity{};        // mean fluid velocity [m/s], global frame; zero air where no valve blows
};

class JetBar {
 public:
  /// Checks the placement (unit, perpendicular vectors; pitch > 0; valves > 0) and throws
  /// std::invalid_argument saying what is wrong.
  JetBar(FieldGeometry geometry, const BarPlacement& placement);

  /// Supplies the valve's velocities (lazily: a scene that never opens a valve never reads them).
  /// The field must have the geometry given at construction.
  void set_field(JetField field);
  bool has_field() const noexcept { return has_field_; }

  int valves() const noexcept { return placement_.valves; }
  const BarPlacement& placement() const noexcept { return placement_; }

  /// Axis-aligned global bounds of all valves' boxes (lo, hi).
  const std::array<Vec3, 2>& bounds() const noexcept { return bounds_; }

  /// True if the global point lies in at least one valve's box.
  bool inside(const Vec3& x) const noexcept;

  /// Fluid velocity [m/s, global] at a global point with the valves flagged in `open` blowing.
  Vec3 velocity(const Vec3& x, const std::vector<unsigned char>& open) const;

  /// The fluid velocity a body sees (paper, section 3.3): the mean over the cubes whose
  /// centres lie inside at least one of its spheres and inside the field. The cube lattice is
  /// valve 0's, continued along the bar (it is every valve's own lattice when the pitch is a
  /// multiple of the spacing). A body too small to contain a cube centre takes the field at
  /// its centre of mass. Not reentrant (uses a scratch buffer of the bar).
  BodySample sample_body(const std::vector<Sphere>& spheres, const Vec3& centre_of_mass,
                         const std::vector<unsigned char>& open) const;

 private:
  Vec3 to_local(const Vec3& x) const noexcept;   // global -> valve 0's local frame
  bool inside_local(const Vec3& p) const noexcept;
  Vec3 velocity_local(const Vec3& p, const std::vector<unsigned char>& open) const;
  void valve_range(double a, int& first, int& last) const noexcept;

  FieldGeometry geometry_;
  BarPlacement placement_;
  Vec3 b_axis_{};
  Vec3 origin0_{};  // local origin of valve 0
  std::array<Vec3, 2> bounds_{};
  JetField field_;
  bool has_field_ = false;
  mutable std::vector<std::array<double, 4>> scratch_;  // sample_body's spheres in the local frame
};

}  // namespace sorter::jet

#endif
