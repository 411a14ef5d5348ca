// SPDX-License-Identifier: GPL-3.0-or-later
// A CSV file that rank 0 writes for a sorter fix (rows gathered there with gather_rows).
#ifndef LMP_SORTER_ROOT_CSV_FILE_H
#define LMP_SORTER_ROOT_CSV_FILE_H

#include <cstdio>
#include <string>

namespace LAMMPS_NS {

class LAMMPS;

class RootCsvFile {
 public:
  // Collective: rank 0 creates `path` and writes the header line; if it cannot, every rank stops
  // with an error that names the fix style, the file and the reason.
  RootCsvFile(LAMMPS *lmp, const char *style, const std::string &path, const char *header);
  ~RootCsvFile();
  RootCsvFile(const RootCsvFile &) = delete;
  RootCsvFile &operator=(const RootCsvFile &) = delete;

  // The stream on rank 0, nullptr on the other ranks.
  FILE *stream() const { return file_; }
  const std::string &path() const { return path_; }

 private:
  FILE *file_ = nullptr;
  std::string path_;
};

}  // namespace LAMMPS_NS

#endif
