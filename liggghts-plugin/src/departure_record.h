// SPDX-License-Identifier: GPL-3.0-or-later
// The record that hands multi-sphere bodies from a belt stage to a flight stage: fix
// sorter/departures writes it, fix sorter/release reads it. One row per body, the state right
// after the position update of the step in which its centre of mass passed the departure plane:
// position and orientation at that step's time t, velocity and angular momentum at t - dt/2, as
// velocity Verlet holds them then. A flight stage that inserts the body there continues its
// trajectory as the belt stage would have (docs/separation.md, "Staged runs").
#ifndef LMP_SORTER_DEPARTURE_RECORD_H
#define LMP_SORTER_DEPARTURE_RECORD_H

#include <stdexcept>
#include <string>
#include <vector>

namespace LAMMPS_NS {

struct Departure {
  long id;           // body tag in the belt stage
  long step;         // time step after whose position update the state was taken
  double t;          // simulation time of that step [s]
  int clump_type;    // fix multisphere's clumptype: the particletemplate/multisphere it came from
  int type;          // atom type of its spheres
  int color;         // colour class (0 accept, 1 reject)
  double mass;       // [kg], to check that the flight stage has the same templates
  double x[3];       // centre of mass at t [m]
  double v[3];       // centre-of-mass velocity at t - dt/2 [m/s]
  double omega[3];   // angular velocity [1/s]
  double angmom[3];  // angular momentum in space coordinates at t - dt/2 [kg m^2/s]
  double quat[4];    // orientation at t (fix multisphere's quaternion)
};

class DepartureRecordError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The CSV header and one row (with its line end): every real with 17 significant digits, so that a
// double is read back exactly.
extern const char *const kDepartureHeader;
std::string departure_line(const Departure &d);

// A departure as kDepartureRowWidth doubles, the Departure fields in order: how ranks exchange
// them (gather_rows, MPI_Bcast).
constexpr int kDepartureRowWidth = 23;
void departure_to_row(const Departure &d, double *row);
Departure departure_from_row(const double *row);

// Every row of a record, in file order. Throws DepartureRecordError naming the file and line for an
// unreadable file, a wrong header, a malformed or non-finite field, or rows out of step order.
std::vector<Departure> read_departures(const std::string &path);

}  // namespace LAMMPS_NS

#endif
