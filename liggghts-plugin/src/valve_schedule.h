// SPDX-License-Identifier: GPL-3.0-or-later
// The open intervals of each valve of a bar: openings from any number of deciders (tracker
// commands, in-DEM predictors, a static schedule), merged where they overlap. No LIGGGHTS.
#ifndef SORTER_VALVE_SCHEDULE_H
#define SORTER_VALVE_SCHEDULE_H

#include <string>
#include <vector>

namespace sorter::jet {

struct Opening {
  int valve;
  double open;   // [s]
  double close;  // [s], > open
};

class ValveSchedule {
 public:
  explicit ValveSchedule(int valves);

  enum class Outcome {
    scheduled,  // in time
    late,       // began before `now`: applies from now on
    expired,    // ended at or before `now`: dropped
  };

  /// Adds an opening of `valve` over [open, close). `now` is the current simulation time.
  /// Throws std::out_of_range for a valve outside 0..valves()-1 and std::invalid_argument
  /// unless open < close and both are finite.
  Outcome add(const Opening& opening, double now);

  /// A valve is open at t if t lies in one of its intervals [open, close).
  bool is_open(int valve, double t) const;
  /// Flags (1 = open) of every valve at t; also drops the intervals that ended at or before t.
  /// Returns the number of open valves.
  int open_at(double t, std::vector<unsigned char>& flags);
  /// True if no valve will open at t or later (nothing scheduled).
  bool idle_after(double t) const;

  /// Every interval still scheduled (merged), by valve and time: with late() and scheduled(),
  /// all a checkpoint needs to restore the schedule.
  std::vector<Opening> openings() const;
  /// The schedule that openings() and the counts describe (throws as add() does).
  static ValveSchedule restored(int valves, const std::vector<Opening>& openings, long scheduled, long late);

  int valves() const noexcept { return static_cast<int>(intervals_.size()); }
  long late() const noexcept { return late_; }
  long scheduled() const noexcept { return scheduled_; }

 private:
  struct Interval {
    double open, close;
  };
  std::vector<std::vector<Interval>> intervals_;  // per valve, sorted, disjoint
  long late_ = 0;
  long scheduled_ = 0;
};

/// Reads a schedule file: one opening per line, "valve t_open t_close", '#' comments and blank
/// lines allowed. Throws sorter::exchange::FormatError naming the file and line.
std::vector<Opening> read_schedule(const std::string& path, int valves);

}  // namespace sorter::jet

#endif
