// SPDX-License-Identifier: GPL-3.0-or-later
// A CSV file that rank 0 writes for a sorter fix (rows gathered there with gather_rows). Every
// write is checked: a full disk stops the run with the fix style, the file and the reason, never
// leaves a file cut short in silence.
#ifndef LMP_SORTER_ROOT_CSV_FILE_H
#define LMP_SORTER_ROOT_CSV_FILE_H

#include <cstdint>
#include <cstdio>
#include <string>

namespace LAMMPS_NS {

class LAMMPS;

class RootCsvFile {
 public:
  // Collective: rank 0 opens `path` for appending (creating it); if it cannot, every rank stops
  // with an error that names the fix style, the file and the reason. Nothing in the file changes
  // yet: the first write empties it and writes the header, unless continue_at() came first.
  RootCsvFile(LAMMPS *lmp, const char *style, const std::string &path, const char *header);
  ~RootCsvFile();
  RootCsvFile(const RootCsvFile &) = delete;
  RootCsvFile &operator=(const RootCsvFile &) = delete;

  // Rank 0: unless begun, empties the file and writes the header. The record fixes call it in
  // init(), so that a file never shows an earlier run's rows once a run has started.
  void begin();

  // Collective, before anything is written: the record continues a checkpoint at which the file
  // held `length` bytes; later rows (a killed run's, past the checkpoint) are cut off. A file
  // shorter than that is not the record the checkpoint continues: every rank stops, naming it.
  void continue_at(std::int64_t length);

  // Collective, for a checkpoint: flushes (a failure stops the run as flush() does) and returns
  // the file's length in bytes on rank 0 (0 on the other ranks).
  std::int64_t checkpoint_length();

  const std::string &path() const { return path_; }

  // Rank 0: appends text (a printf format). After a failed write nothing more is written, and
  // the next flush reports the failure. Other ranks: nothing.
  void print(const char *format, ...) __attribute__((format(printf, 2, 3)));

  // Rank 0: hands what print() wrote to the system. Returns "" or, for the first failed write,
  // "cannot write FILE: REASON" (once; afterwards the file stays silent), for a fix that reports
  // rank 0's errors itself.
  std::string flush_on_root();

  // Collective: flush_on_root(); on a failure every rank stops with "Fix STYLE: " and its message
  // (error->all).
  // While the run stops on an error (stopping_on_error()), the message goes to stderr instead.
  void flush();

  // Collective, for a record rewritten as a whole: flushes, closes and renames the file to
  // `final_path`, so that readers never see half of it; a failure stops the run as flush() does.
  void replace(const std::string &final_path);

  // Rank 0, as the run stops on an error: appends the comment line that marks the record as ended
  // early, "# ended early: ...", saying whether the rows the fix held were written, and flushes.
  void mark_ended_early(bool held_rows_written);

 private:
  void report(const std::string &problem) const;

  LAMMPS *lmp_;
  std::string style_;
  FILE *file_ = nullptr;
  std::string path_;
  std::string header_;
  bool begun_ = false;
  int error_number_ = 0;  // errno of the first failed write, 0 while all went well
  bool reported_ = false;
};

}  // namespace LAMMPS_NS

#endif
