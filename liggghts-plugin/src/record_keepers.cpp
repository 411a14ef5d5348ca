// SPDX-License-Identifier: GPL-3.0-or-later
#include "record_keepers.h"

#include <algorithm>
#include <vector>

namespace LAMMPS_NS {

namespace {

std::vector<RecordKeeper *> &keepers() {
  static std::vector<RecordKeeper *> registered;
  return registered;
}

bool stopping = false;

}  // namespace

void keep_records(RecordKeeper *keeper) { keepers().push_back(keeper); }

void forget_records(RecordKeeper *keeper) {
  std::vector<RecordKeeper *> &all = keepers();
  all.erase(std::remove(all.begin(), all.end(), keeper), all.end());
}

void write_held_records(bool all_ranks) {
  // At a normal end no fix is left. Once only: an error raised while the fixes write (in LIGGGHTS
  // code they call) comes back here through MPI_Finalize or MPI_Abort.
  if (stopping || keepers().empty()) return;
  stopping = true;
  for (RecordKeeper *keeper : keepers()) keeper->write_held_records(all_ranks);
}

bool stopping_on_error() { return stopping; }

}  // namespace LAMMPS_NS
