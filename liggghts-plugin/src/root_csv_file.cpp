// SPDX-License-Identifier: GPL-3.0-or-later
#include "root_csv_file.h"

#include "error.h"
#include "lammps.h"

#include <mpi.h>

#include <cerrno>
#include <cstring>

namespace LAMMPS_NS {

RootCsvFile::RootCsvFile(LAMMPS *lmp, const char *style, const std::string &path, const char *header) : path_(path) {
  int rank = 0;
  MPI_Comm_rank(lmp->world, &rank);
  int error_number = 0;
  if (rank == 0) {
    file_ = std::fopen(path.c_str(), "w");
    if (!file_) error_number = errno;
    else if (std::fprintf(file_, "%s\n", header) < 0 || std::fflush(file_) != 0) error_number = errno ? errno : EIO;
  }
  MPI_Bcast(&error_number, 1, MPI_INT, 0, lmp->world);
  if (error_number != 0) {
    const std::string message = std::string("Fix ") + style + ": cannot write " + path + ": " + std::strerror(error_number);
    lmp->error->all(FLERR, message.c_str());
  }
}

RootCsvFile::~RootCsvFile() {
  if (file_) std::fclose(file_);
}

}  // namespace LAMMPS_NS
