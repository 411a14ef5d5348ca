// SPDX-License-Identifier: GPL-3.0-or-later
// Record fixes hold rows in memory between flushes. LIGGGHTS ends a run on an error without
// deleting its fixes: Error::all (and fix_error, compute_error, ...) finalizes MPI and exits,
// Error::one aborts MPI. The launcher therefore calls write_held_records() from its MPI_Finalize
// and MPI_Abort (launcher.cpp), and every record fix still alive writes what it holds and marks
// its file as ended early. At a normal end the fixes are deleted, and flushed, before MPI ends.
#ifndef LMP_SORTER_RECORD_KEEPERS_H
#define LMP_SORTER_RECORD_KEEPERS_H

namespace LAMMPS_NS {

class RecordKeeper {
 public:
  // Writes what the fix holds and the ended-early marker (RootCsvFile::mark_ended_early).
  // all_ranks: every rank of the run calls it, so it may gather rows; otherwise this rank alone
  // does (one rank aborts the others) and it must not wait for any other rank.
  virtual void write_held_records(bool all_ranks) = 0;

 protected:
  RecordKeeper() = default;
  ~RecordKeeper() = default;
};

// A fix registers at the end of its constructor and leaves first thing in its destructor, in the
// same order on every rank (fixes are created and deleted collectively).
void keep_records(RecordKeeper *keeper);
void forget_records(RecordKeeper *keeper);

// Called as MPI ends: lets every registered fix write what it holds, in the order of
// registration. Runs once; a write that fails meanwhile is reported on stderr.
void write_held_records(bool all_ranks);

// True from the first call of write_held_records on: the run is stopping on an error.
bool stopping_on_error();

}  // namespace LAMMPS_NS

#endif
