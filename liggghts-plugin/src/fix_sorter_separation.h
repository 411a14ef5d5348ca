// SPDX-License-Identifier: GPL-3.0-or-later
// fix ID group sorter/separation file FILE splitter PX PY PZ NX NY NZ catch_z Z [keyword value ...]
// The record that scores a sort: for every body, at the end of each run, its colour and mass,
// the compartment of the separation container it fell into (accept or reject, by the splitter
// plane), whether a predictor opened a valve for it, and its belt-end and bar crossings.
#ifdef FIX_CLASS

FixStyle(sorter/separation,FixSorterSeparation)

#else

#ifndef LMP_FIX_SORTER_SEPARATION_H
#define LMP_FIX_SORTER_SEPARATION_H

#include "body_access.h"
#include "fix.h"
#include "record_keepers.h"
#include "step_crossings.h"

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

namespace LAMMPS_NS {

class FixSorterPredict;

class FixSorterSeparation : public Fix, private RecordKeeper {
 public:
  FixSorterSeparation(class LAMMPS *, int, char **);
  ~FixSorterSeparation() override;
  int setmask() override;
  void init() override;
  void setup(int) override;
  void post_force(int) override;
  void end_of_step() override;
  void post_run() override;
  void write_restart(FILE *) override;
  void restart(char *) override;

 private:
  enum Compartment { kNone = 0, kAccept = 1, kReject = 2 };
  struct Record {  // what this rank saw of one body; ranks' records are merged on rank 0
    int type = 0;
    double mass = 0.0;
    double belt_end[4];  // t, y, vx, vy at the first forward crossing of the belt end (t NaN: none)
    double bar[2];       // t, y at the first forward crossing of the bar plane
    int compartment = kNone;
    double caught[3];    // t, x, y when it fell through the catch level
  };

  Record &record_of(const BodyState &b);
  void register_bodies(bool all);
  using MergedRecords = std::map<std::pair<int, int>, std::vector<double>>;  // (clump, tag) -> row
  MergedRecords merged_records();
  void write(bool ended_early);
  void write_held_records(bool all_ranks) override;

  std::string filename_;
  double splitter_point_[3] = {0.0, 0.0, 0.0};
  double splitter_normal_[3] = {0.0, 0.0, 0.0};  // points into the reject compartment
  double catch_z_ = 0.0;
  double belt_end_x_ = 0.0;
  double bar_x_ = 0.075;
  std::vector<std::string> predict_ids_;
  std::vector<FixSorterPredict *> predictors_;

  BodyAccess bodies_;
  ColourClasses colours_;
  std::unique_ptr<StepCrossings> planes_x_;  // belt end and bar
  std::unique_ptr<StepCrossings> catch_;     // z = catch_z
  std::unordered_map<std::int64_t, Record> records_;  // key: (clump << 32) | tag
  int max_tag_seen_[2] = {0, 0};  // sphere, clump: newly created bodies have larger tags
  bool writing_ = false;           // in write(); still true if an error stopped the run there
};

}  // namespace LAMMPS_NS

#endif
#endif
