// SPDX-License-Identifier: GPL-3.0-or-later
// fix ID group sorter/valves file FILE actuator FIX-ID [select COLUMN VALUE]
// Valve openings decided elsewhere (a tracker's replay, the predictions of a ground-truth run),
// read from a CSV with the columns nozzle, t_open, t_close and handed to a nozzle bar at the start
// of the run: the valves of a flight stage.
#ifdef FIX_CLASS

FixStyle(sorter/valves,FixSorterValves)

#else

#ifndef LMP_FIX_SORTER_VALVES_H
#define LMP_FIX_SORTER_VALVES_H

#include "fix.h"

#include <string>
#include <vector>

namespace LAMMPS_NS {

class FixSorterValves : public Fix {
 public:
  FixSorterValves(class LAMMPS *, int, char **);
  int setmask() override;
  void init() override;
  void setup(int) override;
  double compute_scalar() override;

  struct Command {
    int valve;
    double t_open, t_close;
  };

 private:
  std::vector<Command> read(const std::string &path) const;

  std::string actuator_id_;
  class ValveActuator *actuator_ = nullptr;  // found in init()
  std::string select_column_, select_value_;
  std::vector<Command> commands_;  // rank 0's, in file order
  bool sent_ = false;
  double count_ = 0.0;
};

}  // namespace LAMMPS_NS

#endif
#endif
