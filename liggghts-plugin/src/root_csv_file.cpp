// SPDX-License-Identifier: GPL-3.0-or-later
#include "root_csv_file.h"

#include "gather_rows.h"
#include "record_keepers.h"

#include "error.h"
#include "lammps.h"
#include "update.h"

#include <mpi.h>

#include <cerrno>
#include <cstdarg>
#include <cstring>

namespace LAMMPS_NS {

RootCsvFile::RootCsvFile(LAMMPS *lmp, const char *style, const std::string &path, const char *header)
    : lmp_(lmp), style_(style), path_(path) {
  int rank = 0;
  MPI_Comm_rank(lmp->world, &rank);
  if (rank == 0) {
    file_ = std::fopen(path.c_str(), "w");
    if (!file_) error_number_ = errno;
    else print("%s\n", header);
  }
  flush();
}

RootCsvFile::~RootCsvFile() {
  if (file_) std::fclose(file_);  // the owning fix flushed it: nothing is left to fail
}

void RootCsvFile::print(const char *format, ...) {
  if (!file_ || error_number_ != 0) return;
  va_list values;
  va_start(values, format);
  if (std::vfprintf(file_, format, values) < 0) error_number_ = errno ? errno : EIO;
  va_end(values);
}

std::string RootCsvFile::flush_on_root() {
  if (file_ && error_number_ == 0 && std::fflush(file_) != 0) error_number_ = errno ? errno : EIO;
  if (error_number_ == 0 || reported_) return "";
  reported_ = true;
  return "cannot write " + path_ + ": " + std::strerror(error_number_);
}

void RootCsvFile::report(const std::string &problem) const {
  if (problem.empty()) return;
  const std::string message = "Fix " + style_ + ": " + problem;
  if (stopping_on_error()) {
    std::fprintf(stderr, "ERROR: %s\n", message.c_str());  // LIGGGHTS has closed its screen and log
    return;
  }
  lmp_->error->all(FLERR, message.c_str());
}

void RootCsvFile::flush() {
  const std::string problem = flush_on_root();
  if (stopping_on_error()) report(problem);  // not collective: only this rank may be left
  else report(broadcast_text(lmp_->world, problem));
}

void RootCsvFile::replace(const std::string &final_path) {
  std::string problem = flush_on_root();
  if (file_) {
    const int closed = std::fclose(file_);
    const int close_error = errno;
    file_ = nullptr;
    if (problem.empty() && closed != 0)
      problem = "cannot write " + path_ + ": " + std::strerror(close_error);
    else if (problem.empty() && std::rename(path_.c_str(), final_path.c_str()) != 0)
      problem = "cannot rename " + path_ + " to " + final_path + ": " + std::strerror(errno);
  }
  if (stopping_on_error()) report(problem);
  else report(broadcast_text(lmp_->world, problem));
}

void RootCsvFile::mark_ended_early(bool held_rows_written) {
  if (!file_) return;
  print("# ended early: the run stopped on an error at step " BIGINT_FORMAT " (t = %.9g s)%s\n",
        lmp_->update->ntimestep, lmp_->update->get_cur_time(),
        held_rows_written ? "" : "; the rows held since the last flush are lost");
  report(flush_on_root());
}

}  // namespace LAMMPS_NS
