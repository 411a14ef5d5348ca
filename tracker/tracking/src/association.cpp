// SPDX-License-Identifier: GPL-3.0-or-later
#include "sorter/tracking/association.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace sorter::tracking {

GlobalNearestNeighbour::GlobalNearestNeighbour(AssociationParameters parameters) : parameters_(parameters) {
  const auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
  if (!positive(parameters_.gate)) throw std::invalid_argument("association gate must be finite and > 0");
  if (!positive(parameters_.miss_cost) || !positive(parameters_.birth_cost)) {
    throw std::invalid_argument("association miss and birth costs must be finite and > 0");
  }
}

int GlobalNearestNeighbour::find_root(int node) {
  while (parent_[node] != node) {
    parent_[node] = parent_[parent_[node]];  // path halving
    node = parent_[node];
  }
  return node;
}

const std::vector<int>& GlobalNearestNeighbour::associate(const std::vector<Innovation>& tracks,
                                                          const std::vector<Position>& measurements) {
  const int track_count = static_cast<int>(tracks.size());
  const int measurement_count = static_cast<int>(measurements.size());
  measurement_of_track_.assign(track_count, -1);
  track_of_measurement_.assign(measurement_count, -1);
  edges_.clear();
  largest_cluster_ = 0;
  if (track_count == 0 || measurement_count == 0) return measurement_of_track_;

  // Gating: measurements sorted by x, each track sweeps its bounding box.
  by_x_.resize(measurement_count);
  std::iota(by_x_.begin(), by_x_.end(), 0);
  std::sort(by_x_.begin(), by_x_.end(), [&](int a, int b) { return measurements[a].x() < measurements[b].x(); });
  sorted_x_.resize(measurement_count);
  for (int k = 0; k < measurement_count; ++k) sorted_x_[k] = measurements[by_x_[k]].x();
  const double gate = parameters_.gate;
  for (int t = 0; t < track_count; ++t) {
    const Innovation& s = tracks[t];
    const double half_x = std::sqrt(gate * s.covariance(0, 0));
    const double half_y = std::sqrt(gate * s.covariance(1, 1));
    const double x0 = s.predicted.x(), y0 = s.predicted.y();
    auto k = static_cast<int>(std::lower_bound(sorted_x_.begin(), sorted_x_.end(), x0 - half_x) - sorted_x_.begin());
    for (; k < measurement_count && sorted_x_[k] <= x0 + half_x; ++k) {
      const int m = by_x_[k];
      if (std::fabs(measurements[m].y() - y0) > half_y) continue;
      const double d2 = s.squared_distance(measurements[m]);
      if (d2 <= gate) edges_.push_back({t, m, d2});
    }
  }
  if (edges_.empty()) return measurement_of_track_;

  // Connected components of the gate graph: nodes 0..T-1 are tracks, T.. are measurements.
  const int nodes = track_count + measurement_count;
  parent_.resize(nodes);
  std::iota(parent_.begin(), parent_.end(), 0);
  for (const Edge& e : edges_) {
    const int a = find_root(e.track), b = find_root(track_count + e.measurement);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
  }
  component_of_root_.assign(nodes, -1);
  int components = 0;
  for (const Edge& e : edges_) {
    const int root = find_root(e.track);
    if (component_of_root_[root] < 0) component_of_root_[root] = components++;
  }
  // Edges bucketed by component (counting sort keeps the gating order inside a bucket).
  edge_start_.assign(components + 1, 0);
  for (const Edge& e : edges_) ++edge_start_[component_of_root_[find_root(e.track)] + 1];
  std::partial_sum(edge_start_.begin(), edge_start_.end(), edge_start_.begin());
  edge_order_.resize(edges_.size());
  cursor_.assign(edge_start_.begin(), edge_start_.end() - 1);
  for (int k = 0; k < static_cast<int>(edges_.size()); ++k) {
    edge_order_[cursor_[component_of_root_[find_root(edges_[k].track)]]++] = k;
  }

  local_index_.assign(nodes, -1);
  for (int c = 0; c < components; ++c) {
    const int first = edge_start_[c], last = edge_start_[c + 1];
    if (last - first == 1) {
      // The common case: one track, one measurement, nobody else in either gate.
      const Edge& e = edges_[edge_order_[first]];
      if (e.distance <= parameters_.miss_cost + parameters_.birth_cost) {
        measurement_of_track_[e.track] = e.measurement;
        track_of_measurement_[e.measurement] = e.track;
      }
      largest_cluster_ = std::max(largest_cluster_, 2);
      continue;
    }
    collect_cluster(first, last, track_count);
    const int size = static_cast<int>(component_tracks_.size() + component_measurements_.size());
    largest_cluster_ = std::max(largest_cluster_, size);
    if (size <= parameters_.dense_cluster_limit) {
      solve_dense(first, last, track_count);
    } else {
      solve_sparse(first, last, track_count);
    }
    for (int t : component_tracks_) local_index_[t] = -1;
    for (int m : component_measurements_) local_index_[track_count + m] = -1;
  }
  return measurement_of_track_;
}

void GlobalNearestNeighbour::collect_cluster(int first, int last, int track_count) {
  component_tracks_.clear();
  component_measurements_.clear();
  for (int k = first; k < last; ++k) {
    const Edge& e = edges_[edge_order_[k]];
    if (local_index_[e.track] < 0) {
      local_index_[e.track] = static_cast<int>(component_tracks_.size());
      component_tracks_.push_back(e.track);
    }
    const int node = track_count + e.measurement;
    if (local_index_[node] < 0) {
      local_index_[node] = static_cast<int>(component_measurements_.size());
      component_measurements_.push_back(e.measurement);
    }
  }
}

void GlobalNearestNeighbour::solve_dense(int first, int last, int track_count) {
  const int a = static_cast<int>(component_tracks_.size());
  const int b = static_cast<int>(component_measurements_.size());
  // Rows: a tracks, then b birth rows; columns: b measurements, then a miss columns.
  const int n = a + b;
  augmented_.assign(static_cast<std::size_t>(n) * n, forbidden);
  const auto at = [&](int r, int col) -> double& { return augmented_[static_cast<std::size_t>(r) * n + col]; };
  for (int k = first; k < last; ++k) {
    const Edge& e = edges_[edge_order_[k]];
    at(local_index_[e.track], local_index_[track_count + e.measurement]) = e.distance;
  }
  for (int i = 0; i < a; ++i) at(i, b + i) = parameters_.miss_cost;
  for (int j = 0; j < b; ++j) {
    at(a + j, j) = parameters_.birth_cost;
    for (int i = 0; i < a; ++i) at(a + j, b + i) = 0.0;
  }
  const Assignment& solution = solver_.solve(CostView{augmented_.data(), n, n});
  for (int i = 0; i < a; ++i) {
    const int col = solution.column_of_row[i];
    if (col >= 0 && col < b) {
      measurement_of_track_[component_tracks_[i]] = component_measurements_[col];
      track_of_measurement_[component_measurements_[col]] = component_tracks_[i];
    }
  }
}

void GlobalNearestNeighbour::solve_sparse(int first, int last, int track_count) {
  const int a = static_cast<int>(component_tracks_.size());
  const int b = static_cast<int>(component_measurements_.size());
  // Edges of the cluster grouped by local track (the bucket is in gating order, i.e. by track).
  sparse_.rows = a;
  sparse_.cols = b + a;
  sparse_.row_start.assign(a + 1, 0);
  for (int k = first; k < last; ++k) ++sparse_.row_start[local_index_[edges_[edge_order_[k]].track] + 1];
  for (int i = 0; i < a; ++i) ++sparse_.row_start[i + 1];  // the miss column
  std::partial_sum(sparse_.row_start.begin(), sparse_.row_start.end(), sparse_.row_start.begin());
  sparse_.column.resize(sparse_.row_start.back());
  sparse_.cost.resize(sparse_.row_start.back());
  std::vector<int>& cursor = cursor_;
  cursor.assign(sparse_.row_start.begin(), sparse_.row_start.end() - 1);
  for (int k = first; k < last; ++k) {
    const Edge& e = edges_[edge_order_[k]];
    const int row = local_index_[e.track];
    sparse_.column[cursor[row]] = local_index_[track_count + e.measurement];
    sparse_.cost[cursor[row]++] = e.distance - parameters_.birth_cost;
  }
  for (int i = 0; i < a; ++i) {
    sparse_.column[cursor[i]] = b + i;
    sparse_.cost[cursor[i]++] = parameters_.miss_cost;
  }
  const std::vector<int>& column_of_row = sparse_solver_.solve(sparse_);
  for (int i = 0; i < a; ++i) {
    const int col = column_of_row[i];
    if (col < b) {
      measurement_of_track_[component_tracks_[i]] = component_measurements_[col];
      track_of_measurement_[component_measurements_[col]] = component_tracks_[i];
    }
  }
}

}  // namespace sorter::tracking
