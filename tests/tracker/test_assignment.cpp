// SPDX-License-Identifier: GPL-3.0-or-later
// The assignment solver against brute force: every small random instance we can afford.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <random>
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
  SparseRows two_rows_one_column{2, 1, {0, 1, 2}, {0, 0}, {1.0, 2.0}};
  CHECK_THROWS_WITH(sparse.solve(two_rows_one_column), Catch::Contains("cannot be assigned"));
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
