// SPDX-License-Identifier: GPL-3.0-or-later
// fix ID group sorter/departures x X file FILE [reject_types T ...] [flush N] [hold_max T]
//     [settle T] [contacts FILE]
// Records the whole state of every multi-sphere body once its centre of mass has passed the plane
// x = X and it touches no body that has not: the hand-over from a belt stage to a flight stage
// (fix sorter/release; the rule is hand_over.h's).
#ifdef FIX_CLASS

FixStyle(sorter/departures,FixSorterDepartures)

#else

#ifndef LMP_FIX_SORTER_DEPARTURES_H
#define LMP_FIX_SORTER_DEPARTURES_H

#include "body_access.h"
#include "fix.h"
#include "record_keepers.h"
#include "root_csv_file.h"

#include <map>
#include <memory>
#include <set>
#include <unordered_set>
#include <utility>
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
  void write_restart(FILE *) override;
  void restart(char *) override;
  double compute_scalar() override;
  double compute_vector(int n) override;

 private:
  void hand_over_step();
  void retract(long tag);
  std::map<long, long>::iterator settle(std::map<long, long>::iterator provisional);
  void settle_all();
  void flush();
  void write_held_records(bool all_ranks) override;

  double plane_x_ = 0.0;
  int flush_every_ = 1000;
  double hold_max_ = 0.02;  // [s] longest a due body is held back by a contact
  long hold_max_steps_ = 0;
  double settle_ = 0.02;  // [s] how long a departure stays provisional
  long settle_steps_ = 0;
  ColourClasses colours_;
  class FixMultisphere *multisphere_ = nullptr;
  BodyAccess bodies_;
  std::unique_ptr<RootCsvFile> file_;
  std::unique_ptr<RootCsvFile> contacts_file_;
  std::vector<double> due_rows_;        // this rank's due bodies' states, taken after the position update
  std::vector<double> rows_;            // rank 0: settled departures since the last flush
  std::map<long, std::vector<double>> provisional_rows_;  // rank 0
  std::vector<double> contact_rows_;    // rank 0: late contacts since the last flush
  std::set<long> written_;              // rank 0: bodies already in the file (a body departs once)
  double departed_ = 0.0;               // bodies written (rank 0)
  // The same on every rank (every rank decides from the same gathered bodies):
  std::unordered_set<long> departed_tags_;
  std::map<long, long> held_since_;     // due bodies held back, and the step since which
  std::map<long, long> provisional_;    // departures that may still be retracted, and their steps
  std::set<long> forced_;               // provisional, but departed touching: reported, never retracted
  std::set<long> touched_in_flight_;    // provisional, and touched another departed body since
  std::set<std::pair<long, long>> late_pairs_;
  std::set<long> late_bodies_;
  long held_bodies_ = 0;                // bodies that departed after being held back
  long longest_hold_ = 0;               // [steps]
  long retracted_ = 0;
};

}  // namespace LAMMPS_NS

#endif
#endif
