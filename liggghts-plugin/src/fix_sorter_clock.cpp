// SPDX-License-Identifier: GPL-3.0-or-later
#include "fix_sorter_clock.h"

#include "fix_args.h"

#include "comm.h"
#include "error.h"
#include "update.h"

#include <cmath>
#include <cstring>
#include <string>

namespace LAMMPS_NS {

namespace {

constexpr const char *kStyle = "sorter/clock";

}  // namespace

FixSorterClock::FixSorterClock(LAMMPS *lammps, int narg, char **arg) : Fix(lammps, narg, arg) {
  FixArgs args(lmp, kStyle, narg, arg);
  if (narg > 3) args.unknown_keyword(3);
  restart_global = 1;
}

int FixSorterClock::setmask() { return 0; }

void FixSorterClock::write_restart(FILE *fp) {
  const double time = update->get_cur_time();
  if (comm->me != 0) return;
  const int size = sizeof(time);
  fwrite(&size, sizeof(int), 1, fp);
  fwrite(&time, sizeof(time), 1, fp);
}

// Called on every rank when the fix is defined after read_restart, with what it wrote: the
// time at the restart file's step, which read_restart has made the current step.
void FixSorterClock::restart(char *buf) {
  double time;
  std::memcpy(&time, buf, sizeof(time));
  if (!std::isfinite(time) || time < 0.0) {
    error->all(FLERR, (std::string("Fix ") + kStyle + ": the restart file's time " + std::to_string(time) +
                       " s is not a time: the file is damaged").c_str());
  }
  update->atime = time;
  update->atimestep = update->ntimestep;
}

}  // namespace LAMMPS_NS
