// SPDX-License-Identifier: GPL-3.0-or-later
// Rectangular linear assignment (Jonker-Volgenant: column reduction, augmenting row
// reduction, shortest augmenting paths).
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

namespace sorter::tracking {

/// Marks a pair that may not be assigned.
constexpr double forbidden = std::numeric_limits<double>::infinity();

/// A dense row-major cost matrix that the caller owns; entries are finite or `forbidden`.
struct CostView {
  const double* data = nullptr;
  int rows = 0;
  int cols = 0;
  double at(int row, int col) const { return data[static_cast<std::size_t>(row) * cols + col]; }
};

struct Assignment {
  std::vector<int> column_of_row;  ///< -1: row left unassigned
  std::vector<int> row_of_column;  ///< -1: column left unassigned
  int size = 0;                    ///< number of assigned pairs
  double cost = 0.0;               ///< sum of the assigned pairs' costs
};

namespace detail {
/// The cost used when a matrix holds forbidden pairs: compared lexicographically.
struct LexicographicCost {
  std::int64_t forbidden_count = 0;  ///< forbidden pairs used (exact integer)
  double value = 0.0;                ///< sum of allowed costs
};

template <class Cost>
struct JonkerVolgenantWorkspace {
  std::vector<Cost> square_costs;  ///< the padded (or converted) matrix when needed
  std::vector<Cost> price;         ///< column dual variables v
  std::vector<Cost> distance;      ///< shortest-path distances
};
}  // namespace detail

/// Solves: among all assignments (each row to at most one column and vice versa, never a
/// forbidden pair) of maximum cardinality, find one of minimum total cost.
///
/// Forbidden pairs are exact: when the matrix holds any, costs become lexicographic pairs
/// (number of forbidden pairs used, sum of allowed costs), so no "big number" can change the
/// answer. A rectangular matrix is padded to a square one with zero-cost rows (or columns),
/// which does not change the optimum. Every phase is bounded: augmenting row reduction
/// runs at most two passes of at most 8 n steps each (a floating-point tie cannot make it
/// cycle), and each shortest-path search scans every column at most once.
///
/// The solver keeps its workspace between calls, so a tracker that solves one problem per
/// frame does not allocate in steady state. Not thread-safe; use one solver per thread.
class AssignmentSolver {
public:
  /// `augmenting_row_reduction = false` skips that phase, leaving all remaining rows to the
  /// shortest augmenting paths: slower, the same optimum; tests use it to exercise that phase.
  explicit AssignmentSolver(bool augmenting_row_reduction = true)
      : augmenting_row_reduction_(augmenting_row_reduction) {}

  /// Throws std::invalid_argument on NaN, -infinity, or |cost| > 1e150 (overflow guard).
  const Assignment& solve(const CostView& costs);

private:
  template <class Cost>
  void solve_square(int n, const Cost* cost, detail::JonkerVolgenantWorkspace<Cost>& work);

  bool augmenting_row_reduction_;
  Assignment result_;
  detail::JonkerVolgenantWorkspace<double> real_;
  detail::JonkerVolgenantWorkspace<detail::LexicographicCost> lexicographic_;
  // Jonker-Volgenant integer state, reused between calls.
  std::vector<int> row_column_, column_row_, free_rows_, column_list_, predecessor_, matches_;
};

/// A sparse problem in which every row must be assigned: row i may take the columns
/// `column[k]` at `cost[k]` for k in [row_start[i], row_start[i+1]). Solved with
/// Jonker-Volgenant shortest augmenting paths, one row at a time, Dijkstra over a binary heap:
/// each search stays near its row, so a crowded frame costs about the number of edges, not
/// n^3. Used by the association for large clusters, where every track has its own "miss"
/// column and a full row assignment always exists.
///
/// Accepted: rows, cols >= 0; row_start of rows + 1 non-decreasing offsets from 0 to
/// column.size() == cost.size(); columns in [0, cols); costs finite, |cost| <= 1e150, may be
/// negative; a row may be empty. A row may list a column only once: the solver knows a row's
/// edge by its column, and the association never lists a pair twice, so a duplicate is a bug
/// upstream and is refused rather than merged.
struct SparseRows {
  int rows = 0;
  int cols = 0;
  std::vector<int> row_start;  ///< rows + 1 offsets
  std::vector<int> column;
  std::vector<double> cost;
};

class SparseRowAssignmentSolver {
public:
  /// Returns the column of every row, minimising the total cost. Throws std::invalid_argument,
  /// naming the row and column, on anything SparseRows does not accept, and std::runtime_error
  /// if the rows cannot all be assigned (more rows than columns, an empty row, too few
  /// columns shared between some rows).
  const std::vector<int>& solve(const SparseRows& problem);

private:
  std::vector<int> column_of_row_, row_of_column_, predecessor_, touched_, settled_, entry_of_column_;
  std::vector<double> price_, distance_;
  std::vector<char> reached_, done_;
  std::vector<std::pair<double, int>> heap_;
};

}  // namespace sorter::tracking
