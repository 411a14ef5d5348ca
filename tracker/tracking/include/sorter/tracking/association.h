// SPDX-License-Identifier: GPL-3.0-or-later
// Global nearest neighbour data association (paper section 2.2): one assignment of the
// frame's measurements to the tracks that minimises the sum of squared Mahalanobis distances.
#pragma once

#include <cmath>
#include <vector>

#include "sorter/tracking/assignment.h"
#include "sorter/tracking/kalman_filter.h"

namespace sorter::tracking {

struct AssociationParameters {
  /// Chi-square gate on the squared Mahalanobis distance (2 degrees of freedom);
  /// 13.8155 keeps 99.9 % of true measurements.
  double gate = 13.8155;
  /// Cost of leaving a track without a measurement in this frame.
  double miss_cost = 13.8155 / 2.0;
  /// Cost of starting a new track from a measurement.
  double birth_cost = 13.8155 / 2.0;
  /// Clusters of up to this many tracks + measurements are solved with the dense
  /// Jonker-Volgenant solver, larger ones with the sparse shortest-augmenting-path solver.
  int dense_cluster_limit = 64;
};

/// Solves  min  sum_{assigned (t, m)} d2(t, m) + miss_cost * #unassigned tracks
///                                             + birth_cost * #unassigned measurements
/// over all assignments using only pairs inside the gate. The problem splits into the
/// connected components of the gate graph; each is solved exactly with the Jonker-Volgenant
/// solver on the usual augmented matrix (tracks + birth rows, measurements + miss columns),
/// so the cost of a frame grows with the size of its crowded clusters, not with n^3. A
/// cluster larger than dense_cluster_limit (gates that percolate through a crowded frame)
/// goes to the sparse solver instead: rows are tracks, columns are the measurements (cost
/// d2 - birth_cost, since each used measurement saves its birth) and one miss column per
/// track (cost miss_cost); the same optimum, in time near-linear in the gated pairs.
/// Candidates are the measurements inside each track's gate ellipse's bounding box (half
/// widths sqrt(gate S_xx), sqrt(gate S_yy)): a sweep over the measurements sorted by x where
/// the box's x range holds few, else a binary search in y per strip of them that it overlaps.
class GlobalNearestNeighbour {
public:
  explicit GlobalNearestNeighbour(AssociationParameters parameters = {});

  const AssociationParameters& parameters() const noexcept { return parameters_; }

  /// One innovation per track, one position per measurement. Returns, per track, the index
  /// of its measurement or -1. Buffers are reused between calls.
  const std::vector<int>& associate(const std::vector<Innovation>& tracks, const std::vector<Position>& measurements);

  /// After associate(): per measurement, its track or -1 (a birth).
  const std::vector<int>& track_of_measurement() const noexcept { return track_of_measurement_; }
  /// After associate(): the number of gated pairs and the size of the largest cluster.
  std::size_t gated_pairs() const noexcept { return edges_.size(); }
  int largest_cluster() const noexcept { return largest_cluster_; }

private:
  struct Edge {
    int track;
    int measurement;
    double distance;
  };
  struct Candidate {
    int rank;  // in by_x_
    double distance;
  };
  void sort_measurements(const std::vector<Position>& measurements);
  void index_strips(const std::vector<Position>& measurements);
  struct GateBox {  // a gate ellipse's bounding box
    double x, y, half_x, half_y;
  };
  /// The exact tests of a measurement already within the box's x range: inside it in y, then
  /// inside the gate ellipse (d2, its squared distance). Inline: it runs for every candidate.
  bool in_gate(const Innovation& innovation, const GateBox& box, const Position& z, double& d2) const {
    if (std::fabs(z.y() - box.y) > box.half_y) return false;
    d2 = innovation.squared_distance(z);
    return d2 <= parameters_.gate;
  }
  void gate_in_strips(int track, const Innovation& innovation, const GateBox& box, int lowest,
                      const std::vector<Position>& measurements);
  int find_root(int node);
  void solve_dense(int first, int last, int track_count);
  void solve_sparse(int first, int last, int track_count);
  void collect_cluster(int first, int last, int track_count);

  AssociationParameters parameters_;
  AssignmentSolver solver_;
  SparseRowAssignmentSolver sparse_solver_;
  SparseRows sparse_;
  std::vector<int> measurement_of_track_, track_of_measurement_;
  std::vector<int> by_x_;             // measurement indices sorted by x
  std::vector<double> sorted_x_;      // their x
  std::vector<int> rank_by_y_;        // per strip of by_x_, its ranks (positions in by_x_) sorted by y
  std::vector<double> y_by_y_;        // their y
  bool strips_ready_ = false;         // rank_by_y_ and y_by_y_ hold this frame's strips
  std::vector<Candidate> candidates_;
  std::vector<Edge> edges_;
  std::vector<int> parent_, component_of_root_, edge_start_, edge_order_, cursor_;
  std::vector<int> local_index_, component_tracks_, component_measurements_;
  std::vector<double> augmented_;
  int largest_cluster_ = 0;
};

}  // namespace sorter::tracking
