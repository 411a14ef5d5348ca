// SPDX-License-Identifier: GPL-3.0-or-later
// fix ID group sorter/departures x X file FILE [reject_types T ...] [flush N]
// Records the whole state of every multi-sphere body as its centre of mass first passes the plane
// x = X: the hand-over from a belt stage to a flight stage (fix sorter/release).
#ifdef FIX_CLASS

FixStyle(sorter/departures,FixSorterDepartures)

#else

#ifndef LMP_FIX_SORTER_DEPARTURES_H
#define LMP_FIX_SORTER_DEPARTURES_H

#include "body_access.h"
#include "fix.h"
#include "record_keepers.h"
#include "root_csv_file.h"

#include <memory>
#include <set>
#include <vector>

namespace LAMMPS_NS {

class FixSorterDepartures : public Fix, private RecordKeeper {
 public:
  FixSorterDepartures(class LAMMPS *, int, char **);
  ~FixSorterDepartures() override;
  int setmask() override;
  void init() override;
  void post_integrate() override;
  void end_of_step() override;
  void post_run() override;
  double compute_scalar() override;

 private:
  void flush();
  void write_held_records(bool all_ranks) override;

  double plane_x_ = 0.0;
  int flush_every_ = 1000;
  ColourClasses colours_;
  class FixMultisphere *multisphere_ = nullptr;
  std::unique_ptr<RootCsvFile> file_;
  std::vector<double> rows_;      // this rank's departures since the last flush
  std::set<long> written_;        // rank 0: bodies already in the file (a body departs once)
  double departed_ = 0.0;         // bodies written (rank 0)
};

}  // namespace LAMMPS_NS

#endif
#endif
