// SPDX-License-Identifier: GPL-3.0-or-later
// Global nearest neighbour: the global optimum, not the greedy one; brute force on random scenes.
#include <algorithm>
#include <random>
#include <vector>

#include <Eigen/LU>

#include <catch2/catch.hpp>

#include "sorter/tracking/association.h"

using namespace sorter::tracking;

namespace {

Innovation innovation_at(double x, double y, double variance) {
  Innovation s;
  s.predicted << x, y;
  s.covariance = Covariance2::Identity() * variance;
  s.inverse = Covariance2::Identity() / variance;
  return s;
}

double total_cost(const std::vector<Innovation>& tracks, const std::vector<Position>& measurements,
                  const std::vector<int>& measurement_of_track, const AssociationParameters& p) {
  double cost = 0.0;
  std::vector<bool> used(measurements.size(), false);
  for (std::size_t t = 0; t < tracks.size(); ++t) {
    const int m = measurement_of_track[t];
    if (m < 0) {
      cost += p.miss_cost;
      continue;
    }
    used[m] = true;
    cost += tracks[t].squared_distance(measurements[m]);
  }
  for (bool u : used) cost += u ? 0.0 : p.birth_cost;
  return cost;
}

// Every assignment inside the gate, miss and birth costs included.
void search(const std::vector<Innovation>& tracks, const std::vector<Position>& measurements,
            const AssociationParameters& p, std::size_t t, std::vector<int>& current, std::vector<bool>& used,
            double& best) {
  if (t == tracks.size()) {
    best = std::min(best, total_cost(tracks, measurements, current, p));
    return;
  }
  current[t] = -1;
  search(tracks, measurements, p, t + 1, current, used, best);
  for (std::size_t m = 0; m < measurements.size(); ++m) {
    if (used[m] || tracks[t].squared_distance(measurements[m]) > p.gate) continue;
    used[m] = true;
    current[t] = static_cast<int>(m);
    search(tracks, measurements, p, t + 1, current, used, best);
    used[m] = false;
  }
  current[t] = -1;
}

}  // namespace

TEST_CASE("association is global, not greedy", "[association]") {
  // Greedy nearest neighbour takes the closest pair (track 2, measurement 0.6) first and
  // leaves track 1 with a far one; the global optimum pairs 1-0.6 and 2-1.7.
  GlobalNearestNeighbour gnn(AssociationParameters{13.8155, 6.9, 6.9});
  const std::vector<Innovation> tracks = {innovation_at(0.0, 0.0, 1.0), innovation_at(1.0, 0.0, 1.0)};
  const std::vector<Position> measurements = {Position(0.6, 0.0), Position(1.7, 0.0)};
  const std::vector<int>& assigned = gnn.associate(tracks, measurements);
  CHECK(assigned == std::vector<int>{0, 1});
  CHECK(gnn.track_of_measurement() == std::vector<int>{0, 1});
}

TEST_CASE("association uses the innovation covariance (Mahalanobis, not Euclidean)", "[association]") {
  // A track uncertain along x prefers a measurement 2 units along x over one 1 unit along y.
  Innovation s = innovation_at(0.0, 0.0, 1.0);
  s.covariance << 4.0, 0.0, 0.0, 0.25;
  s.inverse = s.covariance.inverse();
  GlobalNearestNeighbour gnn;
  const std::vector<int>& assigned = gnn.associate({s}, {Position(0.0, 1.0), Position(2.0, 0.0)});
  CHECK(assigned == std::vector<int>{1});
  CHECK(gnn.track_of_measurement() == std::vector<int>{-1, 0});
}

TEST_CASE("gating: nothing outside the chi-square gate is assigned", "[association]") {
  GlobalNearestNeighbour gnn(AssociationParameters{9.0, 4.5, 4.5});
  const std::vector<int>& assigned = gnn.associate({innovation_at(0.0, 0.0, 1.0)}, {Position(3.01, 0.0)});
  CHECK(assigned == std::vector<int>{-1});
  CHECK(gnn.associate({innovation_at(0.0, 0.0, 1.0)}, {Position(2.99, 0.0)}) == std::vector<int>{0});
  CHECK(gnn.associate({}, {Position(0.0, 0.0)}).empty());
  CHECK(gnn.associate({innovation_at(0.0, 0.0, 1.0)}, {}) == std::vector<int>{-1});
}

TEST_CASE("association matches brute force on random crowded scenes", "[association]") {
  // dense_cluster_limit 0 sends every cluster to the sparse solver, 1000 every one to the dense.
  const int limit = GENERATE(0, 1000);
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> position(0.0, 4.0);
  std::uniform_real_distribution<double> variance(0.2, 1.5);
  std::uniform_int_distribution<int> count(0, 6);
  GlobalNearestNeighbour gnn(AssociationParameters{9.0, 3.0, 4.0, limit});
  for (int repeat = 0; repeat < 3000; ++repeat) {
    std::vector<Innovation> tracks(count(rng));
    for (Innovation& s : tracks) {
      s = innovation_at(position(rng), position(rng), 1.0);
      const double a = variance(rng), b = variance(rng), c = 0.5 * std::sqrt(a * b) * (2.0 * position(rng) / 4.0 - 1.0);
      s.covariance << a, c, c, b;
      s.inverse = s.covariance.inverse();
    }
    std::vector<Position> measurements(count(rng));
    for (Position& z : measurements) z << position(rng), position(rng);
    const std::vector<int> assigned = gnn.associate(tracks, measurements);
    std::vector<int> current(tracks.size(), -1);
    std::vector<bool> used(measurements.size(), false);
    double best = 1e300;
    search(tracks, measurements, gnn.parameters(), 0, current, used, best);
    INFO("limit " << limit << " repeat " << repeat);
    for (std::size_t t = 0; t < tracks.size(); ++t) {
      if (assigned[t] >= 0) REQUIRE(tracks[t].squared_distance(measurements[assigned[t]]) <= gnn.parameters().gate);
    }
    REQUIRE(total_cost(tracks, measurements, assigned, gnn.parameters()) == Approx(best).margin(1e-9));
  }
}

TEST_CASE("gating finds exactly the pairs inside the gate, whatever the number of measurements", "[association]") {
  // A belt-like frame: long across (y), short along (x), with repeated x values (a column of
  // bodies) and gates of every size; the gated pairs are counted by brute force.
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> x(0.0, 0.1), y(-0.09, 0.09), sigma(0.0002, 0.01);
  for (const int n : {1, 2, 3, 10, 17, 100, 401, 2000}) {
    std::vector<Position> measurements;
    for (int m = 0; m < n; ++m) measurements.emplace_back(m % 7 == 0 ? 0.05 : x(rng), y(rng));
    std::vector<Innovation> tracks;
    for (int t = 0; t < 300; ++t) {
      Innovation s = innovation_at(x(rng), y(rng), 1.0);
      const double sx = sigma(rng), sy = sigma(rng);
      s.covariance << sx * sx, 0.3 * sx * sy, 0.3 * sx * sy, sy * sy;
      s.inverse = s.covariance.inverse();
      tracks.push_back(s);
    }
    GlobalNearestNeighbour gnn;
    gnn.associate(tracks, measurements);
    std::size_t inside = 0;
    for (const Innovation& s : tracks) {
      for (const Position& z : measurements) inside += s.squared_distance(z) <= gnn.parameters().gate ? 1 : 0;
    }
    INFO(n << " measurements");
    CHECK(gnn.gated_pairs() == inside);
  }
}

TEST_CASE("dense and sparse cluster solvers agree on large crowded frames", "[association]") {
  // 400 tracks and 420 measurements in a small square: gates percolate into big clusters.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> position(0.0, 30.0);
  std::normal_distribution<double> jitter(0.0, 0.7);
  for (int repeat = 0; repeat < 5; ++repeat) {
    std::vector<Innovation> tracks(400);
    std::vector<Position> measurements;
    for (Innovation& s : tracks) {
      s = innovation_at(position(rng), position(rng), 1.0);
      if (measurements.size() < 380) measurements.emplace_back(s.predicted.x() + jitter(rng), s.predicted.y() + jitter(rng));
    }
    while (measurements.size() < 420) measurements.emplace_back(position(rng), position(rng));
    GlobalNearestNeighbour dense(AssociationParameters{13.8155, 6.9, 6.9, 1 << 20});
    GlobalNearestNeighbour sparse(AssociationParameters{13.8155, 6.9, 6.9, 0});
    const std::vector<int> a = dense.associate(tracks, measurements);
    const std::vector<int> b = sparse.associate(tracks, measurements);
    REQUIRE(dense.largest_cluster() > 40);
    CHECK(total_cost(tracks, measurements, a, dense.parameters()) ==
          Approx(total_cost(tracks, measurements, b, sparse.parameters())).margin(1e-9));
  }
}
