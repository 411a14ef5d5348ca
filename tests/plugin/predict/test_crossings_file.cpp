// SPDX-License-Identifier: GPL-3.0-or-later
#include "crossings_file.h"

#include <catch2/catch.hpp>

#include <cstdio>
#include <fstream>
#include <string>

using namespace LAMMPS_NS;

namespace {

std::string write_file(const std::string &name, const std::string &text) {
  const std::string path = std::string("crossings_file_test_") + name + ".csv";
  std::ofstream(path) << text;
  return path;
}

const char *kHeader = "id,clump,type,color,dim,plane,direction,t,x,y,z,vx,vy,vz\n";

}  // namespace

TEST_CASE("v_pr is the mean vx of each body's first forward crossing of the plane", "[crossings_file]") {
  const std::string path = write_file("mean", std::string(kHeader) +
      "1,0,1,0,x,0,+1,0.10,0,0,0,1.0,0,0\n"
      "1,0,1,0,x,0,-1,0.11,0,0,0,-0.2,0,0\n"   // backwards: ignored
      "1,0,1,0,x,0,+1,0.12,0,0,0,5.0,0,0\n"    // a later forward crossing of body 1: ignored
      "2,0,2,1,x,0,+1,0.05,0,0,0,1.3,0,0\n"
      "2,1,2,1,x,0,+1,0.07,0,0,0,0.7,0,0\n"    // clump 2 is another body than sphere 2
      "3,0,1,0,x,0.075,+1,0.20,0,0,0,9.0,0,0\n"  // another plane: ignored
      "4,0,1,0,y,0,+1,0.20,0,0,0,9.0,0,0\n");   // another dimension: ignored
  const BeltEndSpeed speed = mean_crossing_speed(path, 0.0);
  CHECK(speed.bodies == 3);
  CHECK(speed.mean_vx == Approx((1.0 + 1.3 + 0.7) / 3.0).epsilon(1e-15));
  std::remove(path.c_str());
}

TEST_CASE("a record that ended early is read up to its marker line", "[crossings_file]") {
  const std::string path = write_file("ended", std::string(kHeader) +
      "1,0,1,0,x,0,+1,0.10,0,0,0,1.0,0,0\n"
      "# ended early: the run stopped on an error at step 3900 (t = 0.039 s)\n");
  const BeltEndSpeed speed = mean_crossing_speed(path, 0.0);
  CHECK(speed.bodies == 1);
  CHECK(speed.mean_vx == 1.0);
  std::remove(path.c_str());
}

TEST_CASE("a bad crossings file names the file, the line and what was expected", "[crossings_file]") {
  const std::string no_column = write_file("no_column", "id,clump,dim,plane,t,vx\n1,0,x,0,0.1,1.0\n");
  CHECK_THROWS_WITH(mean_crossing_speed(no_column, 0.0), Catch::Contains(no_column + ":1: no column 'direction'"));
  const std::string short_row = write_file("short_row", std::string(kHeader) + "1,0,1,0,x,0,+1,0.1\n");
  CHECK_THROWS_WITH(mean_crossing_speed(short_row, 0.0), Catch::Contains(short_row + ":2: 8 fields, expected 14"));
  const std::string none = write_file("none", std::string(kHeader) + "1,0,1,0,x,0.075,+1,0.1,0,0,0,1,0,0\n");
  CHECK_THROWS_WITH(mean_crossing_speed(none, 0.0), Catch::Contains("no forward crossing of the plane x = 0"));
  CHECK_THROWS_WITH(mean_crossing_speed("no/such/file.csv", 0.0), Catch::Contains("no/such/file.csv: cannot read"));
  for (const auto &p : {no_column, short_row, none}) std::remove(p.c_str());
}
