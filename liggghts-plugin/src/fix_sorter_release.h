// SPDX-License-Identifier: GPL-3.0-or-later
// fix ID group sorter/release file FILE [map FILE]
// A flight stage: inserts every multi-sphere body of a sorter/departures record at its recorded step
// in its recorded state (centre, velocity, orientation, spin), so that it continues the flight it
// began in the belt stage. Sets the run's clock to the belt stage's.
#ifdef FIX_CLASS

FixStyle(sorter/release,FixSorterRelease)

#else

#ifndef LMP_FIX_SORTER_RELEASE_H
#define LMP_FIX_SORTER_RELEASE_H

#include "departure_record.h"
#include "fix.h"
#include "record_keepers.h"
#include "root_csv_file.h"

#include <map>
#include <memory>
#include <vector>

namespace LAMMPS_NS {

class FixSorterRelease : public Fix, private RecordKeeper {
 public:
  FixSorterRelease(class LAMMPS *, int, char **);
  ~FixSorterRelease() override;
  int setmask() override;
  void init() override;
  void pre_exchange() override;
  void post_run() override;
  double compute_vector(int) override;

 private:
  void load(const std::string &path);
  void start_clock();
  void release_due();
  void schedule_next();
  void flush_map();
  void write_held_records(bool all_ranks) override;

  std::vector<Departure> record_;
  std::size_t next_ = 0;            // first departure not yet released
  class FixMultisphere *multisphere_ = nullptr;
  std::map<int, class FixTemplateMultisphere *> templates_;  // by clump type
  std::unique_ptr<RootCsvFile> map_file_;
  std::vector<double> map_rows_;    // this rank's (tag here, id in the belt stage, step)
  double released_ = 0.0;           // bodies inserted so far (all ranks)
};

}  // namespace LAMMPS_NS

#endif
#endif
