// SPDX-License-Identifier: GPL-3.0-or-later
#include "sorter/tracking/association.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace sorter::tracking {

namespace {
// Gating sweeps a track's x range when it holds at most sweep_limit measurements, and otherwise
// searches strips of strip_members each sorted by y (5000 bodies in a 0.1 m window put about
// 160 in a gate's x range, 200 bodies about 6). A swept measurement costs about a fiftieth of
// a strip's binary search and sort (callgrind), hence the limit below a strip.
constexpr int sweep_limit = 32;
constexpr int strip_members = 64;
}  // namespace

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

  // Gating: each track's pairs in the order of a sweep over the measurements sorted by x (their
  // rank), whichever way they are found, so that the components, and the assignment's
  // tie-breaking, do not depend on it.
  sort_measurements(measurements);
  const double gate = parameters_.gate;
  for (int t = 0; t < track_count; ++t) {
    const Innovation& s = tracks[t];
    const GateBox box{s.predicted.x(), s.predicted.y(), std::sqrt(gate * s.covariance(0, 0)),
                      std::sqrt(gate * s.covariance(1, 1))};
    const int lowest = static_cast<int>(std::lower_bound(sorted_x_.begin(), sorted_x_.end(), box.x - box.half_x) -
                                        sorted_x_.begin());
    if (lowest + sweep_limit < measurement_count && sorted_x_[lowest + sweep_limit] <= box.x + box.half_x) {
      gate_in_strips(t, s, box, lowest, measurements);  // a crowded x range
      continue;
    }
    for (int rank = lowest; rank < measurement_count && sorted_x_[rank] <= box.x + box.half_x; ++rank) {
      const int m = by_x_[rank];
      double d2;
      if (in_gate(s, box, measurements[m], d2)) edges_.push_back({t, m, d2});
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

void GlobalNearestNeighbour::sort_measurements(const std::vector<Position>& measurements) {
  const int n = static_cast<int>(measurements.size());
  by_x_.resize(n);
  std::iota(by_x_.begin(), by_x_.end(), 0);
  std::sort(by_x_.begin(), by_x_.end(), [&](int a, int b) { return measurements[a].x() < measurements[b].x(); });
  sorted_x_.resize(n);
  for (int k = 0; k < n; ++k) sorted_x_[k] = measurements[by_x_[k]].x();
  strips_ready_ = false;
}

// Strips of strip_members consecutive measurements in x, each strip's members sorted by y, so
// that a track whose x range holds many measurements (a crowded frame across a wide belt)
// looks only at those inside its box in y (a binary search per strip) instead of at all of them.
void GlobalNearestNeighbour::index_strips(const std::vector<Position>& measurements) {
  const int n = static_cast<int>(by_x_.size());
  rank_by_y_.resize(n);
  std::iota(rank_by_y_.begin(), rank_by_y_.end(), 0);
  for (int start = 0; start < n; start += strip_members) {
    const auto first = rank_by_y_.begin() + start, last = rank_by_y_.begin() + std::min(n, start + strip_members);
    std::sort(first, last, [&](int a, int b) { return measurements[by_x_[a]].y() < measurements[by_x_[b]].y(); });
  }
  y_by_y_.resize(n);
  for (int i = 0; i < n; ++i) y_by_y_[i] = measurements[by_x_[rank_by_y_[i]]].y();
  strips_ready_ = true;
}

// The gated pairs of a track whose box holds more than sweep_limit measurements in x: in each
// strip the box overlaps, those inside it in y (a binary search a little wider than the box;
// the box test itself is exact), then put in rank order.
void GlobalNearestNeighbour::gate_in_strips(int track, const Innovation& s, const GateBox& box, int lowest,
                                            const std::vector<Position>& measurements) {
  if (!strips_ready_) index_strips(measurements);
  const int n = static_cast<int>(sorted_x_.size());
  const double y_margin = 1e-9 * (1.0 + std::fabs(box.y) + box.half_y);
  candidates_.clear();
  for (int start = lowest - lowest % strip_members; start < n && sorted_x_[start] <= box.x + box.half_x;
       start += strip_members) {
    const auto first = y_by_y_.begin() + start, last = y_by_y_.begin() + std::min(n, start + strip_members);
    for (auto y = std::lower_bound(first, last, box.y - box.half_y - y_margin);
         y != last && *y <= box.y + box.half_y + y_margin; ++y) {
      const int rank = rank_by_y_[static_cast<std::size_t>(y - y_by_y_.begin())];
      if (rank < lowest || sorted_x_[rank] > box.x + box.half_x) continue;
      double d2;
      if (in_gate(s, box, measurements[by_x_[rank]], d2)) candidates_.push_back({rank, d2});
    }
  }
  std::sort(candidates_.begin(), candidates_.end(), [](const Candidate& a, const Candidate& b) { return a.rank < b.rank; });
  for (const Candidate& c : candidates_) edges_.push_back({track, by_x_[c.rank], c.distance});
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
