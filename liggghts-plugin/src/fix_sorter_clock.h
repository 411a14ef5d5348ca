// SPDX-License-Identifier: GPL-3.0-or-later
// fix ID group sorter/clock
// Carries the simulation time through binary restart files, which in LIGGGHTS 3.8 keep the time
// step number but not the time: without it a restarted run would count time from zero again.
#ifdef FIX_CLASS

FixStyle(sorter/clock,FixSorterClock)

#else

#ifndef LMP_FIX_SORTER_CLOCK_H
#define LMP_FIX_SORTER_CLOCK_H

#include "fix.h"

#include <cstdio>

namespace LAMMPS_NS {

class FixSorterClock : public Fix {
 public:
  FixSorterClock(class LAMMPS *, int, char **);
  int setmask() override;
  void write_restart(FILE *) override;
  void restart(char *) override;
};

}  // namespace LAMMPS_NS

#endif
#endif
