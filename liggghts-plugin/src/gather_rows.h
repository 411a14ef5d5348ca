// SPDX-License-Identifier: GPL-3.0-or-later
// Collects fixed-width numeric rows from every rank on rank 0, where the sorter fixes write their
// CSV files: output is the same for any number of ranks, up to the order in which rows arrive.
#ifndef LMP_SORTER_GATHER_ROWS_H
#define LMP_SORTER_GATHER_ROWS_H

#include <mpi.h>

#include <string>
#include <vector>

namespace LAMMPS_NS {

// Collective. `local` holds this rank's rows (whole rows of a fixed width); returns all ranks' rows
// on rank 0 (rank 0's first, then rank 1's, ...) and an empty vector elsewhere.
std::vector<double> gather_rows(MPI_Comm world, const std::vector<double> &local);

// Collective. As gather_rows, but every rank gets all rows, in the same order.
std::vector<double> gather_rows_everywhere(MPI_Comm world, const std::vector<double> &local);

// Collective: rank 0's `text` on every rank (e.g. an error message only rank 0 could form).
std::string broadcast_text(MPI_Comm world, const std::string &text);

// Sorts rows of `width` values lexicographically by the given columns (stable otherwise).
void sort_rows(std::vector<double> &rows, int width, const std::vector<int> &key_columns);

}  // namespace LAMMPS_NS

#endif
