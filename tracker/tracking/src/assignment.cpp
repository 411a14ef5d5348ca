// SPDX-License-Identifier: GPL-3.0-or-later
// Jonker & Volgenant, "A shortest augmenting path algorithm for dense and sparse linear
// assignment problems", Computing 38 (1987) 325-340, on a square matrix; the public entry
// point reduces rectangular and forbidden-pair problems to it exactly.
#include "sorter/tracking/assignment.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace sorter::tracking {

using detail::LexicographicCost;

namespace detail {
inline LexicographicCost operator+(LexicographicCost a, LexicographicCost b) {
  return {a.forbidden_count + b.forbidden_count, a.value + b.value};
}
inline LexicographicCost operator-(LexicographicCost a, LexicographicCost b) {
  return {a.forbidden_count - b.forbidden_count, a.value - b.value};
}
inline bool operator<(LexicographicCost a, LexicographicCost b) {
  return a.forbidden_count != b.forbidden_count ? a.forbidden_count < b.forbidden_count : a.value < b.value;
}
inline bool operator==(LexicographicCost a, LexicographicCost b) {
  return a.forbidden_count == b.forbidden_count && a.value == b.value;
}
inline bool operator<=(LexicographicCost a, LexicographicCost b) { return !(b < a); }
}  // namespace detail

namespace {

constexpr double largest_cost = 1e150;  // sums of n <= 1e6 such costs stay far from overflow

}  // namespace

template <class Cost>
void AssignmentSolver::solve_square(int n, const Cost* c, detail::JonkerVolgenantWorkspace<Cost>& work) {
  const auto cost = [&](int i, int j) -> const Cost& { return c[static_cast<std::size_t>(i) * n + j]; };
  std::vector<int>& x = row_column_;     // column of row i, -1 free
  std::vector<int>& y = column_row_;     // row of column j, -1 free
  std::vector<Cost>& v = work.price;
  x.assign(n, -1);
  y.assign(n, -1);
  v.assign(n, Cost{});
  matches_.assign(n, 0);
  free_rows_.resize(n);

  // Column reduction, last column first (it leaves more rows free for the cheap phases).
  // The column minima are found row by row, in memory order (first row wins ties).
  std::vector<Cost>& column_min = work.distance;
  std::vector<int>& column_argmin = column_list_;
  column_min.assign(c, c + n);
  column_argmin.assign(n, 0);
  for (int i = 1; i < n; ++i) {
    const Cost* row = c + static_cast<std::size_t>(i) * n;
    for (int j = 0; j < n; ++j) {
      if (row[j] < column_min[j]) {
        column_min[j] = row[j];
        column_argmin[j] = i;
      }
    }
  }
  for (int j = n - 1; j >= 0; --j) {
    const int best_row = column_argmin[j];
    v[j] = column_min[j];
    if (++matches_[best_row] == 1) {
      x[best_row] = j;
      y[j] = best_row;
    } else if (v[j] < v[x[best_row]]) {
      const int previous = x[best_row];
      x[best_row] = j;
      y[j] = best_row;
      y[previous] = -1;
    }
  }

  // Reduction transfer from rows assigned once; collect the unassigned rows.
  int free_count = 0;
  for (int i = 0; i < n; ++i) {
    if (matches_[i] == 0) {
      free_rows_[free_count++] = i;
    } else if (matches_[i] == 1 && n > 1) {
      const int assigned = x[i];
      bool first = true;
      Cost least{};
      for (int j = 0; j < n; ++j) {
        if (j == assigned) continue;
        const Cost reduced = cost(i, j) - v[j];
        if (first || reduced < least) {
          least = reduced;
          first = false;
        }
      }
      v[assigned] = v[assigned] - least;
    }
  }

  // Augmenting row reduction: two passes, each bounded so that rounding cannot make it cycle.
  if (n > 1 && augmenting_row_reduction_) {
    const long step_limit = 8L * n;
    for (int pass = 0; pass < 2 && free_count > 0; ++pass) {
      const int previous_free = free_count;
      free_count = 0;
      long steps = 0;
      int k = 0;
      while (k < previous_free) {
        const int i = free_rows_[k++];
        // Smallest and second smallest reduced cost of row i.
        int j1 = 0, j2 = 1;
        Cost u1 = cost(i, 0) - v[0];
        Cost u2 = cost(i, 1) - v[1];
        if (u2 < u1) {
          std::swap(u1, u2);
          std::swap(j1, j2);
        }
        for (int j = 2; j < n; ++j) {
          const Cost h = cost(i, j) - v[j];
          if (h < u2) {
            if (u1 <= h) {
              u2 = h;
              j2 = j;
            } else {
              u2 = u1;
              j2 = j1;
              u1 = h;
              j1 = j;
            }
          }
        }
        int displaced = y[j1];
        const bool strict = u1 < u2;
        if (strict) {
          v[j1] = v[j1] - (u2 - u1);
        } else if (displaced >= 0) {
          // A tie: take the second column, which may be free.
          j1 = j2;
          displaced = y[j2];
        }
        if (displaced >= 0) x[displaced] = -1;
        x[i] = j1;
        y[j1] = i;
        if (displaced >= 0) {
          if (strict && ++steps < step_limit) {
            free_rows_[--k] = displaced;  // continue the same chain at once
          } else {
            free_rows_[free_count++] = displaced;
          }
        }
      }
    }
  }

  // Shortest augmenting paths (Dijkstra on reduced costs) for the remaining free rows.
  std::vector<Cost>& d = work.distance;
  d.resize(n);
  column_list_.resize(n);
  predecessor_.resize(n);
  std::vector<int>& columns = column_list_;
  std::vector<int>& pred = predecessor_;
  for (int f = 0; f < free_count; ++f) {
    const int start = free_rows_[f];
    for (int j = 0; j < n; ++j) {
      d[j] = cost(start, j) - v[j];
      pred[j] = start;
      columns[j] = j;
    }
    // columns[0, low): scanned; [low, up): at the current minimum, to scan; [up, n): the rest.
    int low = 0, up = 0, last_scanned = -1, end_column = -1;
    Cost minimum{};
    while (end_column < 0) {
      if (up == low) {
        last_scanned = low - 1;
        minimum = d[columns[up++]];
        for (int k = up; k < n; ++k) {
          const int j = columns[k];
          const Cost h = d[j];
          if (h <= minimum) {
            if (h < minimum) {
              up = low;
              minimum = h;
            }
            columns[k] = columns[up];
            columns[up++] = j;
          }
        }
        for (int k = low; k < up; ++k) {
          if (y[columns[k]] < 0) {
            end_column = columns[k];
            break;
          }
        }
      }
      if (end_column >= 0) break;
      const int j1 = columns[low++];
      const int i = y[j1];
      const Cost offset = cost(i, j1) - v[j1] - minimum;
      for (int k = up; k < n; ++k) {
        const int j = columns[k];
        const Cost candidate = cost(i, j) - v[j] - offset;
        if (candidate < d[j]) {
          d[j] = candidate;
          pred[j] = i;
          if (candidate == minimum) {
            if (y[j] < 0) {
              end_column = j;
              break;
            }
            columns[k] = columns[up];
            columns[up++] = j;
          }
        }
      }
    }
    // Prices of the columns finished before the last minimum; then flip the path.
    for (int k = 0; k <= last_scanned; ++k) {
      const int j = columns[k];
      v[j] = v[j] + d[j] - minimum;
    }
    for (int j = end_column;;) {
      const int i = pred[j];
      y[j] = i;
      const int next = x[i];
      x[i] = j;
      j = next;
      if (i == start) break;
    }
  }
}

const Assignment& AssignmentSolver::solve(const CostView& costs) {
  if (costs.rows < 0 || costs.cols < 0) throw std::invalid_argument("assignment: negative matrix size");
  if ((costs.rows > 0 && costs.cols > 0) && costs.data == nullptr) throw std::invalid_argument("assignment: no data");
  const int rows = costs.rows, cols = costs.cols;
  bool any_forbidden = false;
  for (std::size_t k = 0, total = static_cast<std::size_t>(rows) * cols; k < total; ++k) {
    const double value = costs.data[k];
    if (value == forbidden) {
      any_forbidden = true;
    } else if (!(std::fabs(value) <= largest_cost)) {
      throw std::invalid_argument("assignment: cost at row " + std::to_string(k / cols) + ", column " +
                                  std::to_string(k % cols) + " is " + std::to_string(value) +
                                  " (expected a finite cost of magnitude <= 1e150, or +infinity for forbidden)");
    }
  }

  result_.column_of_row.assign(rows, -1);
  result_.row_of_column.assign(cols, -1);
  result_.size = 0;
  result_.cost = 0.0;
  if (rows == 0 || cols == 0) return result_;

  // Square of side n; row r / column c of the square is entry (r, c) or (c, r) of the input.
  const bool transposed = rows > cols;
  const int n = std::max(rows, cols);
  const int real_rows = transposed ? cols : rows;
  const auto input = [&](int r, int c) { return transposed ? costs.at(c, r) : costs.at(r, c); };

  if (!any_forbidden) {
    const double* square = costs.data;
    if (rows != cols) {
      real_.square_costs.assign(static_cast<std::size_t>(n) * n, 0.0);
      for (int r = 0; r < real_rows; ++r)
        for (int c = 0; c < n; ++c) real_.square_costs[static_cast<std::size_t>(r) * n + c] = input(r, c);
      square = real_.square_costs.data();
    }
    solve_square(n, square, real_);
  } else {
    lexicographic_.square_costs.assign(static_cast<std::size_t>(n) * n, LexicographicCost{});
    for (int r = 0; r < real_rows; ++r) {
      for (int c = 0; c < n; ++c) {
        const double value = input(r, c);
        lexicographic_.square_costs[static_cast<std::size_t>(r) * n + c] =
            value == forbidden ? LexicographicCost{1, 0.0} : LexicographicCost{0, value};
      }
    }
    solve_square(n, lexicographic_.square_costs.data(), lexicographic_);
  }

  for (int r = 0; r < real_rows; ++r) {
    const int c = row_column_[r];
    const int row = transposed ? c : r;
    const int col = transposed ? r : c;
    if (row >= rows || col >= cols) continue;  // matched to padding
    const double value = costs.at(row, col);
    if (value == forbidden) continue;
    result_.column_of_row[row] = col;
    result_.row_of_column[col] = row;
    ++result_.size;
    result_.cost += value;
  }
  return result_;
}

}  // namespace sorter::tracking

namespace sorter::tracking {

namespace {

// Refuses what SparseRows' comment does not accept, naming the offending row and column.
// `entry_of_column` is scratch space of p.cols entries.
void check_sparse_rows(const SparseRows& p, std::vector<int>& entry_of_column) {
  const auto refuse = [](const std::string& what) { throw std::invalid_argument("sparse assignment: " + what); };
  if (p.rows < 0 || p.cols < 0) {
    refuse("negative size (" + std::to_string(p.rows) + " rows, " + std::to_string(p.cols) + " columns)");
  }
  if (p.row_start.size() != static_cast<std::size_t>(p.rows) + 1) {
    refuse("row_start has " + std::to_string(p.row_start.size()) + " offsets, expected rows + 1 = " +
           std::to_string(static_cast<long long>(p.rows) + 1));
  }
  if (p.row_start.front() != 0) refuse("row_start[0] is " + std::to_string(p.row_start.front()) + ", expected 0");
  if (p.column.size() != static_cast<std::size_t>(p.row_start.back()) || p.cost.size() != p.column.size()) {
    refuse(std::to_string(p.column.size()) + " columns and " + std::to_string(p.cost.size()) +
           " costs, expected row_start.back() = " + std::to_string(p.row_start.back()) + " of each");
  }
  // Before any row is read: with these, every row lies inside the arrays.
  for (int i = 0; i < p.rows; ++i) {
    if (p.row_start[i + 1] < p.row_start[i]) {
      refuse("row_start decreases at row " + std::to_string(i) + " (" + std::to_string(p.row_start[i]) + " then " +
             std::to_string(p.row_start[i + 1]) + ")");
    }
  }
  // entry_of_column[j]: the last entry that listed column j; it is the current row's when it
  // is >= row_start[i], so one pass finds duplicates without clearing between rows.
  entry_of_column.assign(p.cols, -1);
  for (int i = 0; i < p.rows; ++i) {
    for (int k = p.row_start[i]; k < p.row_start[i + 1]; ++k) {
      const int j = p.column[k];
      const auto where = [&] { return "row " + std::to_string(i) + ", column " + std::to_string(j); };
      if (j < 0 || j >= p.cols) refuse(where() + ": column outside [0, " + std::to_string(p.cols) + ")");
      if (!(std::fabs(p.cost[k]) <= largest_cost)) {
        char cost[32];
        std::snprintf(cost, sizeof cost, "%g", p.cost[k]);  // std::to_string spells 1e200 with 200 digits
        refuse(where() + ": cost " + cost + " (expected finite, of magnitude <= 1e150)");
      }
      if (entry_of_column[j] >= p.row_start[i]) {
        refuse(where() + ": listed twice (entries " + std::to_string(entry_of_column[j]) + " and " +
               std::to_string(k) + ")");
      }
      entry_of_column[j] = k;
    }
  }
  if (p.rows > p.cols) {
    throw std::runtime_error("sparse assignment: more rows (" + std::to_string(p.rows) + ") than columns (" +
                             std::to_string(p.cols) + "), so not every row can be assigned");
  }
}

}  // namespace

const std::vector<int>& SparseRowAssignmentSolver::solve(const SparseRows& p) {
  check_sparse_rows(p, entry_of_column_);
  column_of_row_.assign(p.rows, -1);
  row_of_column_.assign(p.cols, -1);
  price_.assign(p.cols, 0.0);
  distance_.assign(p.cols, 0.0);
  predecessor_.assign(p.cols, -1);
  reached_.assign(p.cols, 0);
  done_.assign(p.cols, 0);

  // Invariant (dual feasibility): for an assigned row i, c(i, j) - v(j) >= c(i, x(i)) - v(x(i))
  // on all its edges, so reduced costs seen by Dijkstra are never negative.
  const auto by_distance = [](const std::pair<double, int>& a, const std::pair<double, int>& b) { return a > b; };
  for (int start = 0; start < p.rows; ++start) {
    touched_.clear();
    settled_.clear();
    heap_.clear();
    const auto relax = [&](int j, double d, int from_row) {
      if (done_[j]) return;
      if (!reached_[j]) {
        reached_[j] = 1;
        touched_.push_back(j);
      } else if (!(d < distance_[j])) {
        return;
      }
      distance_[j] = d;
      predecessor_[j] = from_row;
      heap_.emplace_back(d, j);
      std::push_heap(heap_.begin(), heap_.end(), by_distance);
    };
    for (int k = p.row_start[start]; k < p.row_start[start + 1]; ++k) {
      relax(p.column[k], p.cost[k] - price_[p.column[k]], start);
    }
    int end_column = -1;
    double final_distance = 0.0;
    while (!heap_.empty()) {
      std::pop_heap(heap_.begin(), heap_.end(), by_distance);
      const auto [d, j] = heap_.back();
      heap_.pop_back();
      if (done_[j] || d > distance_[j]) continue;  // a stale entry
      done_[j] = 1;
      if (row_of_column_[j] < 0) {
        end_column = j;
        final_distance = d;
        break;
      }
      settled_.push_back(j);
      // Continue through the row that holds j: its reduced costs relative to j.
      const int i = row_of_column_[j];
      double held = 0.0;
      for (int k = p.row_start[i]; k < p.row_start[i + 1]; ++k) {
        if (p.column[k] == j) held = p.cost[k] - price_[j];
      }
      for (int k = p.row_start[i]; k < p.row_start[i + 1]; ++k) {
        const int next = p.column[k];
        if (next != j) relax(next, d + (p.cost[k] - price_[next]) - held, i);
      }
    }
    if (end_column < 0) {
      throw std::runtime_error("sparse assignment: row " + std::to_string(start) + " cannot be assigned");
    }
    // Prices of the columns settled before the free one, then flip the path.
    for (int j : settled_) price_[j] -= final_distance - distance_[j];
    for (int j = end_column;;) {
      const int i = predecessor_[j];
      const int previous = column_of_row_[i];
      row_of_column_[j] = i;
      column_of_row_[i] = j;
      if (i == start) break;
      j = previous;
    }
    for (int j : touched_) {
      reached_[j] = 0;
      done_[j] = 0;
    }
  }
  return column_of_row_;
}

}  // namespace sorter::tracking
