// SPDX-License-Identifier: GPL-3.0-or-later
// fix ID group sorter/predict linescan V|from FILE | idealcv  file FILE bar X actuator FIX-ID|nozzles N YLO YHI [keyword value ...]
// The line-scan and ideal constant-velocity predictors: at a body's belt-end crossing, predict
// when and where it meets the plane of the jets (sorter::tracking::meet_jet_plane), and for a
// reject-colour body open its valve around that time through a ValveActuator (sorter/nozzlebar).
#ifdef FIX_CLASS

FixStyle(sorter/predict,FixSorterPredict)

#else

#ifndef LMP_FIX_SORTER_PREDICT_H
#define LMP_FIX_SORTER_PREDICT_H

#include "body_access.h"
#include "centroid_error.h"
#include "fix.h"
#include "record_keepers.h"
#include "root_csv_file.h"
#include "step_crossings.h"

#include "sorter/tracking/flight.h"

#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace LAMMPS_NS {

class ValveActuator;

class FixSorterPredict : public Fix, private RecordKeeper {
 public:
  FixSorterPredict(class LAMMPS *, int, char **);
  ~FixSorterPredict() override;
  int setmask() override;
  void init() override;
  void post_force(int) override;
  void end_of_step() override;
  void post_run() override;
  void write_restart(FILE *) override;
  void restart(char *) override;
  double compute_vector(int) override;

  // Bodies (clump?, tag) whose valve this rank opened; sorter/separation gathers them.
  const std::set<std::pair<bool, int>> &targeted() const { return targeted_; }

 private:
  enum class Model { LineScan, IdealCV };
  double read_linescan_speed(const std::string &path);
  void predict(const BodyState &body, double t0, const double *x0, const double *v0);
  int nozzle_at(double y) const;
  void check_actuator_jets() const;
  void flush();
  void write_held_records(bool all_ranks) override;

  Model model_ = Model::IdealCV;
  double linescan_speed_ = 0.0;  // v_pr [m/s]
  sorter::camera::CentroidError linescan_error_{0.0, 1};  // keyword noise
  // bar_x, and with the keyword jets the height and direction of the jets' axes there; the
  // belt end, the line scan's release height and gravity (keywords belt_end, release_z, gravity).
  sorter::tracking::BeltFlight flight_;
  bool release_given_ = false;
  double duration_ = 0.005;      // valve activation d [s]
  double neighbour_radius_ = 0.0;  // keyword neighbor_radius: open the neighbour too this near a border
  std::string actuator_id_;
  ValveActuator *actuator_ = nullptr;
  int nozzles_ = 0;              // valve strips for the nozzle column without an actuator (keyword nozzles)
  double nozzle_y_lo_ = 0.0;
  double nozzle_y_hi_ = 0.0;
  int flush_every_ = 1000;

  BodyAccess bodies_;
  ColourClasses colours_;
  std::unique_ptr<StepCrossings> step_;
  std::unique_ptr<RootCsvFile> file_;
  std::vector<double> rows_;
  std::set<std::pair<bool, int>> targeted_;
  double counts_[2] = {0.0, 0.0};  // predictions, openings scheduled (this rank)
};

}  // namespace LAMMPS_NS

#endif
#endif
