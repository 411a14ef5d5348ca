// SPDX-License-Identifier: GPL-3.0-or-later
// The style table of a real LIGGGHTS instance, without the launcher's post_create hook: why the
// launcher must register again after `clear`.
#include "sorter_styles.h"

#include "input.h"
#include "lammps.h"
#include "modify.h"

#include <catch2/catch.hpp>
#include <mpi.h>

#include <algorithm>
#include <string>
#include <vector>

namespace {

// MPI for the LAMMPS instances of this test executable, finalized at exit.
struct MpiSession {
  MpiSession() {
    int initialized = 0;
    MPI_Initialized(&initialized);
    if (!initialized) MPI_Init(nullptr, nullptr);
  }
  ~MpiSession() {
    int finalized = 0;
    MPI_Finalized(&finalized);
    if (!finalized) MPI_Finalize();
  }
};

LAMMPS_NS::LAMMPS *quiet_liggghts() {
  static MpiSession mpi;
  static std::vector<std::string> words = {"test", "-log", "none", "-screen", "none", "-nocite"};
  static std::vector<char *> argv;
  argv.clear();
  for (auto &w : words) argv.push_back(&w[0]);
  return new LAMMPS_NS::LAMMPS(static_cast<int>(argv.size()), argv.data(), MPI_COMM_WORLD);
}

}  // namespace

TEST_CASE("registered styles are in LIGGGHTS' fix table until clear replaces it", "[registration]") {
  const std::vector<std::string> styles = LAMMPS_NS::sorter_fix_styles();
  REQUIRE(std::find(styles.begin(), styles.end(), "sorter/crossings") != styles.end());

  LAMMPS_NS::LAMMPS *lmp = quiet_liggghts();
  CHECK_FALSE(LAMMPS_NS::sorter_styles_registered(*lmp->modify));  // no hook in this executable
  LAMMPS_NS::register_sorter_styles(*lmp->modify);
  CHECK(LAMMPS_NS::sorter_styles_registered(*lmp->modify));
  lmp->input->one("clear");
  CHECK_FALSE(LAMMPS_NS::sorter_styles_registered(*lmp->modify));
  delete lmp;
}
