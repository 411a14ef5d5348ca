// SPDX-License-Identifier: GPL-3.0-or-later
// fix ID group sorter/crossings dim c1 [c2 ...] file FILE [reject_types T ...] [flush N]
// Records every crossing of a body's centre of mass through the planes dim = c_k, interpolated
// within the time step: the ground truth of the predictions (belt end x = 0, nozzle bar x = 0.075;
// docs/evaluation.md).
#ifdef FIX_CLASS

FixStyle(sorter/crossings,FixSorterCrossings)

#else

#ifndef LMP_FIX_SORTER_CROSSINGS_H
#define LMP_FIX_SORTER_CROSSINGS_H

#include "body_access.h"
#include "fix.h"
#include "record_keepers.h"
#include "root_csv_file.h"
#include "step_crossings.h"

#include <memory>
#include <vector>

namespace LAMMPS_NS {

class FixSorterCrossings : public Fix, private RecordKeeper {
 public:
  FixSorterCrossings(class LAMMPS *, int, char **);
  ~FixSorterCrossings() override;
  int setmask() override;
  void init() override;
  void post_force(int) override;
  void end_of_step() override;
  void post_run() override;
  void write_restart(FILE *) override;
  void restart(char *) override;

 private:
  void flush();
  void write_held_records(bool all_ranks) override;

  BodyAccess bodies_;
  ColourClasses colours_;
  int dim_ = 0;
  std::vector<double> planes_;
  std::vector<sorter::tracking::JetPlane> jets_;  // keyword jets: the plane the valves blow in
  int flush_every_ = 1000;
  std::unique_ptr<RootCsvFile> file_;
  std::unique_ptr<StepCrossings> step_;
  std::vector<double> rows_;  // buffered crossings of this rank, kRowWidth values each
};

}  // namespace LAMMPS_NS

#endif
#endif
