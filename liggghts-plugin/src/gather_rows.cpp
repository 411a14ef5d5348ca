// SPDX-License-Identifier: GPL-3.0-or-later
#include "gather_rows.h"

#include <algorithm>
#include <numeric>

namespace LAMMPS_NS {

std::vector<double> gather_rows(MPI_Comm world, const std::vector<double> &local) {
  int rank = 0, nprocs = 1;
  MPI_Comm_rank(world, &rank);
  MPI_Comm_size(world, &nprocs);
  const int count = static_cast<int>(local.size());
  std::vector<int> counts(rank == 0 ? nprocs : 0);
  MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, world);
  std::vector<int> displs(counts.size(), 0);
  for (std::size_t p = 1; p < counts.size(); ++p) displs[p] = displs[p - 1] + counts[p - 1];
  std::vector<double> all(rank == 0 ? static_cast<std::size_t>(std::accumulate(counts.begin(), counts.end(), 0)) : 0);
  MPI_Gatherv(local.data(), count, MPI_DOUBLE, all.data(), counts.data(), displs.data(), MPI_DOUBLE, 0, world);
  return all;
}

std::vector<double> gather_rows_everywhere(MPI_Comm world, const std::vector<double> &local) {
  int nprocs = 1;
  MPI_Comm_size(world, &nprocs);
  const int count = static_cast<int>(local.size());
  std::vector<int> counts(static_cast<std::size_t>(nprocs));
  MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, world);
  std::vector<int> displs(counts.size(), 0);
  for (std::size_t p = 1; p < counts.size(); ++p) displs[p] = displs[p - 1] + counts[p - 1];
  std::vector<double> all(static_cast<std::size_t>(std::accumulate(counts.begin(), counts.end(), 0)));
  MPI_Allgatherv(local.data(), count, MPI_DOUBLE, all.data(), counts.data(), displs.data(), MPI_DOUBLE, world);
  return all;
}

std::string broadcast_text(MPI_Comm world, const std::string &text) {
  int length = static_cast<int>(text.size());
  MPI_Bcast(&length, 1, MPI_INT, 0, world);
  std::string result = text;
  result.resize(static_cast<std::size_t>(length));
  MPI_Bcast(&result[0], length, MPI_CHAR, 0, world);
  return result;
}

void sort_rows(std::vector<double> &rows, int width, const std::vector<int> &key_columns) {
  const std::size_t n = rows.size() / static_cast<std::size_t>(width);
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    for (int c : key_columns) {
      const double va = rows[a * width + c], vb = rows[b * width + c];
      if (va != vb) return va < vb;
    }
    return false;
  });
  std::vector<double> sorted;
  sorted.reserve(rows.size());
  for (std::size_t r : order) sorted.insert(sorted.end(), rows.begin() + static_cast<long>(r * width),
                                            rows.begin() + static_cast<long>((r + 1) * width));
  rows.swap(sorted);
}

}  // namespace LAMMPS_NS
