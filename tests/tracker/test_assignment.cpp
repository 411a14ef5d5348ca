// SPDX-License-Identifier: GPL-3.0-or-later
// The assignment solver against brute force: every small random instance we can afford.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "sorter/tracking/assignment.h"

using sorter::tracking::Assignment;
using sorter::tracking::AssignmentSolver;
using sorter::tracking::CostView;
using sorter::tracking::forbidden;

namespace {

struct BruteForce {
  int size = -1;
  double cost = 0.0;
};

// Every partial injection rows -> columns without forbidden pairs: maximum size, then minimum cost.
void enumerate(const std::vector<double>& c, int rows, int cols, int row, std::vector<bool>& used, int size,
               double cost, BruteForce& best) {
  if (row == rows) {
    if (size > best.size || (size == best.size && cost < best.cost)) best = {size, cost};
    return;
  }
  enumerate(c, rows, cols, row + 1, used, size, cost, best);  // leave the row unassigned
  for (int j = 0; j < cols; ++j) {
    const double value = c[static_cast<std::size_t>(row) * cols + j];
    if (used[j] || value == forbidden) continue;
    used[j] = true;
    enumerate(c, rows, cols, row + 1, used, size + 1, cost + value, best);
    used[j] = false;
  }
}

BruteForce brute_force(const std::vector<double>& c, int rows, int cols) {
  BruteForce best;
  std::vector<bool> used(cols, false);
  enumerate(c, rows, cols, 0, used, 0, 0.0, best);
  return best;
}

// The answer must be a valid assignment whose reported cost is what it says.
void check_consistent(const Assignment& a, const std::vector<double>& c, int rows, int cols) {
  REQUIRE(a.column_of_row.size() == static_cast<std::size_t>(rows));
  REQUIRE(a.row_of_column.size() == static_cast<std::size_t>(cols));
  int size = 0;
  double cost = 0.0;
  for (int i = 0; i < rows; ++i) {
    const int j = a.column_of_row[i];
    if (j < 0) continue;
    REQUIRE(j < cols);
    REQUIRE(a.row_of_column[j] == i);
    const double value = c[static_cast<std::size_t>(i) * cols + j];
    REQUIRE(value != forbidden);
    ++size;
    cost += value;
  }
  for (int j = 0; j < cols; ++j) {
    if (a.row_of_column[j] >= 0) REQUIRE(a.column_of_row[a.row_of_column[j]] == j);
  }
  REQUIRE(size == a.size);
  REQUIRE(cost == Approx(a.cost).margin(1e-9));
}

}  // namespace

TEST_CASE("assignment matches brute force on small random instances", "[assignment]") {
  // With and without augmenting row reduction, so that the shortest-augmenting-path phase
  // is checked on its own too (after the reduction few rows are left for it).
  const bool reduction = GENERATE(true, false);
  std::mt19937_64 rng(20260415);
  AssignmentSolver solver(reduction);  // one solver for all: reusing the workspace must not leak state
  long instances = 0;
  for (int rows = 0; rows <= 7; ++rows) {
    for (int cols = 0; cols <= 7; ++cols) {
      for (int flavour = 0; flavour < 4; ++flavour) {
        // 0: real costs; 1: small integers (many ties); 2: 30 % forbidden; 3: 70 % forbidden with ties.
        const int repeats = rows * cols > 30 ? 150 : 300;
        for (int repeat = 0; repeat < repeats; ++repeat) {
          std::uniform_real_distribution<double> real(-5.0, 10.0);
          std::uniform_int_distribution<int> small(0, 3);
          std::bernoulli_distribution blocked(flavour == 2 ? 0.3 : flavour == 3 ? 0.7 : 0.0);
          std::vector<double> c(static_cast<std::size_t>(rows) * cols);
          for (double& value : c) {
            value = (flavour == 1 || flavour == 3) ? small(rng) : real(rng);
            if (blocked(rng)) value = forbidden;
          }
          const Assignment& a = solver.solve(CostView{c.data(), rows, cols});
          const BruteForce expected = brute_force(c, rows, cols);
          INFO("reduction " << reduction << " rows " << rows << " cols " << cols << " flavour " << flavour
                             << " repeat " << repeat);
          check_consistent(a, c, rows, cols);
          REQUIRE(a.size == expected.size);
          REQUIRE(a.cost == Approx(expected.cost).margin(1e-9));
          ++instances;
        }
      }
    }
  }
  CHECK(instances > 10000);
}

TEST_CASE("assignment of an all-forbidden matrix is empty and returns", "[assignment]") {
  AssignmentSolver solver;
  for (const auto& [rows, cols] : std::vector<std::pair<int, int>>{{1, 1}, {3, 5}, {6, 2}, {40, 40}}) {
    std::vector<double> c(static_cast<std::size_t>(rows) * cols, forbidden);
    const Assignment& a = solver.solve(CostView{c.data(), rows, cols});
    CHECK(a.size == 0);
    CHECK(a.cost == 0.0);
    CHECK(std::all_of(a.column_of_row.begin(), a.column_of_row.end(), [](int j) { return j == -1; }));
  }
}

TEST_CASE("forbidden pairs are exact where a big number would fail", "[assignment]") {
  // With 1e6 standing in for "forbidden", a real cost of 2e6 would look cheaper than two
  // forbidden pairs. The exact answer keeps the maximum number of allowed pairs.
  const std::vector<double> c = {2e6, 0.0,  //
                                 0.0, forbidden};
  AssignmentSolver solver;
  const Assignment& a = solver.solve(CostView{c.data(), 2, 2});
  CHECK(a.size == 2);
  CHECK(a.cost == 0.0);
  CHECK(a.column_of_row == std::vector<int>{1, 0});

  // One column only, rows compete: the cheaper row must win even when it comes second.
  const std::vector<double> one_column = {10.0, 1.0};
  const Assignment& b = solver.solve(CostView{one_column.data(), 2, 1});
  CHECK(b.size == 1);
  CHECK(b.column_of_row == std::vector<int>{-1, 0});
}

TEST_CASE("assignment rejects NaN and minus infinity, naming the entry", "[assignment]") {
  AssignmentSolver solver;
  std::vector<double> c = {1.0, 2.0, std::nan(""), 4.0};
  CHECK_THROWS_WITH(solver.solve(CostView{c.data(), 2, 2}), Catch::Contains("row 1, column 0"));
  c[2] = -std::numeric_limits<double>::infinity();
  CHECK_THROWS_AS(solver.solve(CostView{c.data(), 2, 2}), std::invalid_argument);
}

TEST_CASE("assignment on larger random matrices agrees with a permutation-invariant check", "[assignment]") {
  // n = 60: too large for brute force, so check optimality through duality instead: the
  // optimum of a square problem does not change when a constant is added to one row.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> real(0.0, 1.0);
  const int n = 60;
  std::vector<double> c(n * n);
  for (double& value : c) value = real(rng);
  AssignmentSolver solver;
  const double base = solver.solve(CostView{c.data(), n, n}).cost;
  for (int j = 0; j < n; ++j) c[5 * n + j] += 3.0;
  CHECK(solver.solve(CostView{c.data(), n, n}).cost == Approx(base + 3.0).margin(1e-9));
  // Shuffling the rows permutes the answer but not its cost.
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);
  std::vector<double> shuffled(n * n);
  for (int i = 0; i < n; ++i) std::copy_n(&c[order[i] * n], n, &shuffled[i * n]);
  CHECK(solver.solve(CostView{shuffled.data(), n, n}).cost == Approx(base + 3.0).margin(1e-9));
}

TEST_CASE("sparse row assignment matches the dense solver and refuses infeasible rows", "[assignment]") {
  using sorter::tracking::SparseRowAssignmentSolver;
  using sorter::tracking::SparseRows;
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> real(-3.0, 5.0);
  std::bernoulli_distribution present(0.4);
  SparseRowAssignmentSolver sparse;
  AssignmentSolver dense;
  for (int repeat = 0; repeat < 2000; ++repeat) {
    const int rows = 1 + repeat % 6, cols = rows + repeat % 4;
    std::vector<double> c(static_cast<std::size_t>(rows) * cols, forbidden);
    SparseRows p;
    p.rows = rows;
    p.cols = cols;
    p.row_start.push_back(0);
    for (int i = 0; i < rows; ++i) {
      for (int j = 0; j < cols; ++j) {
        if (j == i || present(rng)) {  // the diagonal keeps a full row assignment possible
          c[static_cast<std::size_t>(i) * cols + j] = real(rng);
          p.column.push_back(j);
          p.cost.push_back(c[static_cast<std::size_t>(i) * cols + j]);
        }
      }
      p.row_start.push_back(static_cast<int>(p.column.size()));
    }
    const std::vector<int> columns = sparse.solve(p);
    double cost = 0.0;
    std::vector<bool> used(cols, false);
    for (int i = 0; i < rows; ++i) {
      REQUIRE(columns[i] >= 0);
      REQUIRE_FALSE(used[columns[i]]);
      used[columns[i]] = true;
      cost += c[static_cast<std::size_t>(i) * cols + columns[i]];
    }
    const Assignment& expected = dense.solve(CostView{c.data(), rows, cols});
    REQUIRE(expected.size == rows);
    REQUIRE(cost == Approx(expected.cost).margin(1e-9));
  }
  SparseRows two_rows_sharing_one_column{2, 2, {0, 1, 2}, {0, 0}, {1.0, 2.0}};
  CHECK_THROWS_WITH(sparse.solve(two_rows_sharing_one_column), Catch::Contains("row 1 cannot be assigned"));
}

namespace {

// Textbook O(n^2 m) Hungarian method with row and column potentials (rows <= cols, finite
// costs), written independently of the solver: the reference for sizes brute force cannot reach.
double hungarian_reference(const std::vector<double>& c, int rows, int cols) {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(rows + 1, 0.0), v(cols + 1, 0.0);
  std::vector<int> p(cols + 1, 0), way(cols + 1, 0);  // p[j]: row (1-based) holding column j
  for (int i = 1; i <= rows; ++i) {
    p[0] = i;
    int j0 = 0;
    std::vector<double> minv(cols + 1, inf);
    std::vector<bool> used(cols + 1, false);
    do {
      used[j0] = true;
      const int i0 = p[j0];
      double delta = inf;
      int j1 = 0;
      for (int j = 1; j <= cols; ++j) {
        if (used[j]) continue;
        const double cur = c[static_cast<std::size_t>(i0 - 1) * cols + (j - 1)] - u[i0] - v[j];
        if (cur < minv[j]) {
          minv[j] = cur;
          way[j] = j0;
        }
        if (minv[j] < delta) {
          delta = minv[j];
          j1 = j;
        }
      }
      for (int j = 0; j <= cols; ++j) {
        if (used[j]) {
          u[p[j]] += delta;
          v[j] -= delta;
        } else {
          minv[j] -= delta;
        }
      }
      j0 = j1;
    } while (p[j0] != 0);
    do {
      const int j1 = way[j0];
      p[j0] = p[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  double total = 0.0;
  for (int j = 1; j <= cols; ++j) {
    if (p[j] != 0) total += c[static_cast<std::size_t>(p[j] - 1) * cols + (j - 1)];
  }
  return total;
}

}  // namespace

TEST_CASE("assignment matches an independent Hungarian method on medium random instances", "[assignment]") {
  // Large enough that many rows survive augmenting row reduction and go through the
  // shortest-augmenting-path phase, whose price updates the next searches depend on.
  const bool reduction = GENERATE(true, false);
  std::mt19937_64 rng(4242);
  AssignmentSolver solver(reduction);
  int instances = 0;
  for (int repeat = 0; repeat < 400; ++repeat) {
    const int rows = 5 + static_cast<int>(rng() % 60);
    const int cols = rows + static_cast<int>(rng() % 3 == 0 ? rng() % 20 : 0);
    std::vector<double> c(static_cast<std::size_t>(rows) * cols);
    // Real costs, integer ties, costs spanning 12 decades, rank-structured costs.
    const int flavour = repeat % 4;
    std::uniform_real_distribution<double> real(0.0, 1.0);
    std::uniform_int_distribution<int> small(0, 4);
    std::uniform_real_distribution<double> exponent(-6.0, 6.0);
    for (int i = 0; i < rows; ++i) {
      for (int j = 0; j < cols; ++j) {
        double& value = c[static_cast<std::size_t>(i) * cols + j];
        switch (flavour) {
          case 0: value = real(rng); break;
          case 1: value = small(rng); break;
          case 2: value = std::pow(10.0, exponent(rng)); break;
          default: value = real(rng) * (i + 1) + real(rng) * (j + 1); break;
        }
      }
    }
    const double expected = hungarian_reference(c, rows, cols);
    INFO("reduction " << reduction << " repeat " << repeat << " rows " << rows << " cols " << cols);
    const Assignment& a = solver.solve(CostView{c.data(), rows, cols});
    check_consistent(a, c, rows, cols);
    REQUIRE(a.size == rows);
    REQUIRE(a.cost == Approx(expected).epsilon(1e-12).margin(1e-9));
    // The transposed problem has the same optimum.
    std::vector<double> t(c.size());
    for (int i = 0; i < rows; ++i)
      for (int j = 0; j < cols; ++j) t[static_cast<std::size_t>(j) * rows + i] = c[static_cast<std::size_t>(i) * cols + j];
    REQUIRE(solver.solve(CostView{t.data(), cols, rows}).cost == Approx(expected).epsilon(1e-12).margin(1e-9));
    ++instances;
  }
  CHECK(instances == 400);
}

namespace {

using sorter::tracking::SparseRows;

// Every way of giving each row one of its listed entries, no column twice: the cheapest total,
// or +infinity when no such way exists.
void enumerate_sparse(const SparseRows& p, int row, std::vector<bool>& used, double cost, double& best) {
  if (row == p.rows) {
    best = std::min(best, cost);
    return;
  }
  for (int k = p.row_start[row]; k < p.row_start[row + 1]; ++k) {
    const int j = p.column[k];
    if (used[j]) continue;
    used[j] = true;
    enumerate_sparse(p, row + 1, used, cost + p.cost[k], best);
    used[j] = false;
  }
}

double sparse_brute_force(const SparseRows& p) {
  double best = std::numeric_limits<double>::infinity();
  std::vector<bool> used(p.cols, false);
  enumerate_sparse(p, 0, used, 0.0, best);
  return best;
}

}  // namespace

TEST_CASE("sparse row assignment equals brute force and refuses a column listed twice", "[assignment]") {
  using sorter::tracking::SparseRowAssignmentSolver;
  std::mt19937_64 rng(2020);
  std::uniform_real_distribution<double> real(-3.0, 5.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  SparseRowAssignmentSolver sparse;  // one solver throughout: a refusal must not spoil the next call
  int with_duplicates = 0, infeasible = 0, solved = 0;
  for (int repeat = 0; repeat < 2000; ++repeat) {
    const int rows = static_cast<int>(rng() % 7), cols = static_cast<int>(rng() % 7);
    const double density = unit(rng), duplicate_rate = repeat % 2 == 0 ? 0.0 : 0.3 * unit(rng);
    SparseRows p{rows, cols, {0}, {}, {}};
    int first_duplicate_row = -1, first_duplicate_column = -1;
    for (int i = 0; i < rows; ++i) {
      std::vector<int> listed;
      for (int j = 0; j < cols; ++j) {
        if (unit(rng) < density) listed.push_back(j);
        if (unit(rng) < duplicate_rate) listed.push_back(j);
      }
      std::shuffle(listed.begin(), listed.end(), rng);
      for (std::size_t k = 0; k < listed.size(); ++k) {
        if (first_duplicate_row < 0 && std::count(listed.begin(), listed.begin() + static_cast<std::ptrdiff_t>(k), listed[k]) > 0) {
          first_duplicate_row = i;
          first_duplicate_column = listed[k];
        }
        p.column.push_back(listed[k]);
        p.cost.push_back(real(rng));
      }
      p.row_start.push_back(static_cast<int>(p.column.size()));
    }
    INFO("repeat " << repeat << ": " << rows << " x " << cols);
    if (first_duplicate_row >= 0) {
      ++with_duplicates;
      const std::string named =
          "row " + std::to_string(first_duplicate_row) + ", column " + std::to_string(first_duplicate_column);
      REQUIRE_THROWS_AS(sparse.solve(p), std::invalid_argument);
      REQUIRE_THROWS_WITH(sparse.solve(p), Catch::Contains(named + ": listed twice"));
      // What the caller should have passed: the cheapest copy of each pair.
      SparseRows merged{rows, cols, {0}, {}, {}};
      for (int i = 0; i < rows; ++i) {
        const std::size_t row_begin = merged.column.size();
        for (int k = p.row_start[i]; k < p.row_start[i + 1]; ++k) {
          const auto end = merged.column.end();
          const auto found = std::find(merged.column.begin() + static_cast<std::ptrdiff_t>(row_begin), end, p.column[k]);
          if (found == end) {
            merged.column.push_back(p.column[k]);
            merged.cost.push_back(p.cost[k]);
          } else {
            double& kept = merged.cost[static_cast<std::size_t>(found - merged.column.begin())];
            kept = std::min(kept, p.cost[k]);
          }
        }
        merged.row_start.push_back(static_cast<int>(merged.column.size()));
      }
      p = merged;
    }
    const double optimum = sparse_brute_force(p);
    if (optimum == std::numeric_limits<double>::infinity()) {
      ++infeasible;
      REQUIRE_THROWS_AS(sparse.solve(p), std::runtime_error);
      REQUIRE_THROWS_WITH(sparse.solve(p), Catch::Contains("be assigned"));
      continue;
    }
    ++solved;
    const std::vector<int>& column_of_row = sparse.solve(p);
    REQUIRE(column_of_row.size() == static_cast<std::size_t>(rows));
    std::vector<bool> used(cols, false);
    double cost = 0.0;
    for (int i = 0; i < rows; ++i) {
      const int j = column_of_row[i];
      REQUIRE(j >= 0);
      REQUIRE(j < cols);
      REQUIRE_FALSE(used[j]);
      used[j] = true;
      const auto row_begin = p.column.begin() + p.row_start[i], row_end = p.column.begin() + p.row_start[i + 1];
      const auto edge = std::find(row_begin, row_end, j);
      REQUIRE(edge != row_end);  // only listed pairs
      cost += p.cost[static_cast<std::size_t>(edge - p.column.begin())];
    }
    REQUIRE(cost == Approx(optimum).margin(1e-9));
  }
  // Every branch was exercised often.
  CHECK(with_duplicates > 300);
  CHECK(infeasible > 300);
  CHECK(solved > 300);
}

TEST_CASE("sparse row assignment refuses malformed problems with a message that says where", "[assignment]") {
  using sorter::tracking::SparseRowAssignmentSolver;
  SparseRowAssignmentSolver sparse;
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const auto refused = [&](const SparseRows& p, const std::string& message) {
    CHECK_THROWS_AS(sparse.solve(p), std::invalid_argument);
    CHECK_THROWS_WITH(sparse.solve(p), Catch::Contains(message));
  };
  refused({-1, 2, {0}, {}, {}}, "negative size (-1 rows, 2 columns)");
  refused({2, -3, {0, 0, 0}, {}, {}}, "negative size (2 rows, -3 columns)");
  refused({2, 2, {0, 1}, {0}, {1.0}}, "row_start has 2 offsets, expected rows + 1 = 3");
  refused({1, 2, {1, 1}, {0}, {1.0}}, "row_start[0] is 1, expected 0");
  refused({1, 2, {0, 2}, {0, 1}, {1.0}}, "2 columns and 1 costs, expected row_start.back() = 2");
  // A decreasing offset would make a row read outside the arrays.
  refused({2, 2, {0, 2, 1}, {0}, {1.0}}, "row_start decreases at row 1 (2 then 1)");
  refused({2, 2, {0, 1, 2}, {0, 2}, {1.0, 1.0}}, "row 1, column 2: column outside [0, 2)");
  refused({2, 2, {0, 1, 2}, {-1, 0}, {1.0, 1.0}}, "row 0, column -1: column outside [0, 2)");
  refused({2, 2, {0, 1, 2}, {0, 1}, {1.0, nan}}, "row 1, column 1: cost nan");
  refused({2, 2, {0, 1, 2}, {0, 1}, {inf, 1.0}}, "row 0, column 0: cost inf");
  refused({2, 2, {0, 1, 2}, {0, 1}, {1.0, -inf}}, "row 1, column 1: cost -inf");
  refused({2, 2, {0, 1, 2}, {0, 1}, {1e200, 1.0}}, "row 0, column 0: cost 1e+200 (expected finite, of magnitude <= 1e150)");
  refused({2, 3, {0, 1, 4}, {0, 2, 1, 2}, {1.0, 1.0, 2.0, 3.0}}, "row 1, column 2: listed twice (entries 1 and 3)");

  // Well formed but without an assignment of every row: refused as unsolvable.
  const auto unsolvable = [&](const SparseRows& p, const std::string& message) {
    CHECK_THROWS_AS(sparse.solve(p), std::runtime_error);
    CHECK_THROWS_WITH(sparse.solve(p), Catch::Contains(message));
  };
  unsolvable({3, 2, {0, 2, 4, 6}, {0, 1, 0, 1, 0, 1}, {1, 2, 3, 4, 5, 6}},
             "more rows (3) than columns (2), so not every row can be assigned");
  unsolvable({2, 3, {0, 2, 2}, {0, 1}, {1.0, 2.0}}, "row 1 cannot be assigned");  // an empty row
  unsolvable({3, 3, {0, 2, 3, 4}, {0, 2, 0, 0}, {1.0, 2.0, 3.0, 4.0}}, "row 2 cannot be assigned");

  // Empty problems are solved.
  CHECK(sparse.solve({0, 0, {0}, {}, {}}).empty());
  CHECK(sparse.solve({0, 3, {0}, {}, {}}).empty());
  // Negative costs: the optimum, not each row's cheapest column.
  CHECK(sparse.solve({2, 2, {0, 2, 3}, {0, 1, 0}, {-5.0, -1.0, -4.0}}) == std::vector<int>{1, 0});
}
