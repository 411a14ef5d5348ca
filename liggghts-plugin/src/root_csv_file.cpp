// SPDX-License-Identifier: GPL-3.0-or-later
#include "root_csv_file.h"

#include "gather_rows.h"
#include "record_keepers.h"

#include "error.h"
#include "lammps.h"
#include "update.h"

#include <mpi.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdarg>
#include <cstring>

namespace LAMMPS_NS {

RootCsvFile::RootCsvFile(LAMMPS *lmp, const char *style, const std::string &path, const char *header)
    : lmp_(lmp), style_(style), path_(path), header_(header) {
  int rank = 0;
  MPI_Comm_rank(lmp->world, &rank);
  if (rank == 0) {
    file_ = std::fopen(path.c_str(), "a");
    if (!file_) error_number_ = errno;
  }
  report(broadcast_text(lmp_->world, error_number_ ? "cannot write " + path_ + ": " + std::strerror(error_number_) : ""));
}

RootCsvFile::~RootCsvFile() {
  if (file_) std::fclose(file_);  // the owning fix flushed it: nothing is left to fail
}

void RootCsvFile::begin() {
  if (begun_ || !file_) return;
  begun_ = true;
  // Only a regular file has rows of an earlier run to drop (not a pipe or a device such as /dev/full).
  struct stat status {};
  if (::fstat(::fileno(file_), &status) == 0 && S_ISREG(status.st_mode) && ::ftruncate(::fileno(file_), 0) != 0)
    error_number_ = errno;
  print("%s\n", header_.c_str());
}

void RootCsvFile::continue_at(std::int64_t length) {
  std::string problem;
  if (file_) {
    struct stat status {};
    if (std::fflush(file_) != 0 || ::fstat(::fileno(file_), &status) != 0) {
      problem = "cannot read the length of " + path_ + ": " + std::strerror(errno);
    } else if (status.st_size < length) {
      problem = path_ + " holds " + std::to_string(status.st_size) + " bytes, fewer than the " + std::to_string(length) +
                " it held at the checkpoint: it is not the record that the checkpoint continues";
    } else if (::ftruncate(::fileno(file_), static_cast<off_t>(length)) != 0) {
      problem = "cannot cut " + path_ + " back to the checkpoint: " + std::strerror(errno);
    }
    begun_ = true;
  }
  report(broadcast_text(lmp_->world, problem));
}

std::int64_t RootCsvFile::checkpoint_length() {
  struct stat status {};
  std::string problem = flush_on_root();
  if (problem.empty() && file_ && ::fstat(::fileno(file_), &status) != 0)
    problem = "cannot read the length of " + path_ + ": " + std::strerror(errno);
  report(broadcast_text(lmp_->world, problem));
  return file_ ? static_cast<std::int64_t>(status.st_size) : 0;
}

void RootCsvFile::print(const char *format, ...) {
  begin();
  if (!file_ || error_number_ != 0) return;
  va_list values;
  va_start(values, format);
  if (std::vfprintf(file_, format, values) < 0) error_number_ = errno ? errno : EIO;
  va_end(values);
}

std::string RootCsvFile::flush_on_root() {
  begin();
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
