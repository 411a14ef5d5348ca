// SPDX-License-Identifier: GPL-3.0-or-later
// When a body may be handed from the belt stage to a flight stage (fix sorter/departures).
// A flight stage holds only the bodies that have departed, so a body must not depart while it
// touches one that has not: that push would be missing in the flight (docs/separation.md,
// "Staged runs"). A body whose centre has passed the departure plane departs in the first step in
// which every body it touches has departed or departs with it; touching bodies that have all
// passed the plane depart together. A body touched after its departure by one that has not
// departed is a late contact; fix sorter/departures retracts a departure that is still
// provisional (recent, and its body has touched no other departed body since), and reports the
// others: a flight stage cannot reproduce them.
#ifndef LMP_SORTER_HAND_OVER_H
#define LMP_SORTER_HAND_OVER_H

#include <utility>
#include <vector>

namespace LAMMPS_NS {

struct HandOverSphere {
  double x[3];  // centre [m]
  double r;     // radius [m]
};

struct HandOverBody {
  long tag;
  bool departed;      // departed in an earlier step
  bool past_plane;    // its centre of mass lies past the departure plane (not departed: it is due)
  bool must_go;       // due, and held back for as long as allowed: departs now whatever it touches
  bool provisional;   // departed, but the departure may still be retracted
  std::vector<HandOverSphere> spheres;
};

// Spheres of two bodies touch when their centres are nearer than the sum of their radii (the
// granular pair styles' contact).
bool bodies_touch(const HandOverBody &a, const HandOverBody &b);

struct HandOverResult {
  std::vector<long> depart;                          // due bodies that depart in this step
  std::vector<long> held;                            // due bodies held back by a contact
  std::vector<std::pair<long, long>> late_contacts;  // (departed or departing body, body not departed) touching
  // Touching pairs of departed or departing bodies of which one is provisional or departing: a
  // retraction of one would take a contact from the other's flight.
  std::vector<std::pair<long, long>> flight_contacts;
};

// The decision for one step over the bodies near the plane (every body that can touch a due or
// departed one must be among them). Tags must be unique.
HandOverResult hand_over(const std::vector<HandOverBody> &bodies);

// The bodies as flat rows of doubles, as ranks exchange them: tag, departed, past_plane, must_go,
// provisional, sphere count, then x, y, z, r per sphere.
void append_hand_over_body(const HandOverBody &body, std::vector<double> &rows);
// Throws std::invalid_argument for a truncated or malformed buffer.
std::vector<HandOverBody> read_hand_over_bodies(const std::vector<double> &rows);

}  // namespace LAMMPS_NS

#endif
