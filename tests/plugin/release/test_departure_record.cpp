// SPDX-License-Identifier: GPL-3.0-or-later
#include "departure_record.h"

#include <catch2/catch.hpp>

#include <cstdio>
#include <fstream>
#include <string>

using namespace LAMMPS_NS;

namespace {

Departure example() {
  Departure d{};
  d.id = 7;
  d.step = 3282;
  d.t = 0.03282;
  d.clump_type = 1;
  d.type = 2;
  d.color = 1;
  d.mass = 7.16111075e-05;
  for (int k = 0; k < 3; ++k) {
    d.x[k] = 0.1 * (k + 1) / 3.0;
    d.v[k] = -1.0 / (k + 3.0);
    d.omega[k] = 150.0 / (k + 7.0);
    d.angmom[k] = 1e-9 / (k + 11.0);
  }
  for (int k = 0; k < 4; ++k) d.quat[k] = 0.5 / (k + 1.0);
  return d;
}

}  // namespace

TEST_CASE("a departure line reads back exactly, and a record that ended early up to its marker", "[departures]") {
  const Departure d = example();
  const std::string path = "departure_record_test.csv";
  std::ofstream(path) << kDepartureHeader << '\n'
                      << departure_line(d)
                      << "# ended early: the run stopped on an error at step 3900 (t = 0.039 s)\n";
  const std::vector<Departure> rows = read_departures(path);
  REQUIRE(rows.size() == 1);
  const Departure &r = rows[0];
  CHECK((r.id == d.id && r.step == d.step && r.t == d.t && r.clump_type == d.clump_type && r.type == d.type &&
         r.color == d.color && r.mass == d.mass));
  for (int k = 0; k < 3; ++k)
    CHECK((r.x[k] == d.x[k] && r.v[k] == d.v[k] && r.omega[k] == d.omega[k] && r.angmom[k] == d.angmom[k]));
  for (int k = 0; k < 4; ++k) CHECK(r.quat[k] == d.quat[k]);
  std::remove(path.c_str());
}
