// SPDX-License-Identifier: GPL-3.0-or-later
#include "fix_sorter_predict.h"

#include "crossings_file.h"
#include "fix_args.h"
#include "gather_rows.h"
#include "valve_actuator.h"

#include "comm.h"
#include "error.h"
#include "modify.h"
#include "update.h"

#include <mpi.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

namespace LAMMPS_NS {

using namespace FixConst;

namespace {

constexpr const char *kStyle = "sorter/predict";
constexpr const char *kHeader = "model,id,clump,color,t_exit,x_exit,y_exit,vx,vy,t_bar,y_bar,nozzle,t_open,t_close,scheduled";

enum Column { kModel, kId, kClump, kColour, kTExit, kXExit, kYExit, kVx, kVy, kTBar, kYBar, kNozzle, kTOpen, kTClose,
              kScheduled, kRowWidth };

}  // namespace

FixSorterPredict::FixSorterPredict(LAMMPS *lammps, int narg, char **arg) : Fix(lammps, narg, arg), bodies_(lammps) {
  FixArgs args(lmp, kStyle, narg, arg);
  int iarg = 3;
  args.require(iarg, "the model", "linescan V or idealcv");
  std::string speed_file;
  if (args.is(iarg, "linescan")) {
    model_ = Model::LineScan;
    if (args.is(iarg + 1, "from")) {
      speed_file = args.text(iarg + 2, "linescan from", "the sorter/crossings file of a preliminary run");
      iarg += 3;
    } else {
      linescan_speed_ = args.number(iarg + 1, "linescan (the belt-end speed v_pr, or 'from FILE')");
      if (!(linescan_speed_ > 0.0)) args.fail("linescan expects a belt-end speed v_pr > 0");
      iarg += 2;
    }
  } else if (args.is(iarg, "idealcv")) {
    model_ = Model::IdealCV;
    iarg += 1;
  } else {
    args.fail((std::string("expects the model linescan V or idealcv, got '") + arg[iarg] + "'").c_str());
  }

  std::string filename;
  bool nozzles_given = false;
  while (iarg < narg) {
    if (args.is(iarg, "file")) {
      filename = args.text(iarg + 1, "file", "a file name");
      iarg += 2;
    } else if (args.is(iarg, "actuator")) {
      actuator_id_ = args.text(iarg + 1, "actuator", "the ID of a valve fix (sorter/nozzlebar)");
      iarg += 2;
    } else if (args.is(iarg, "belt_end")) {
      belt_end_x_ = args.number(iarg + 1, "belt_end");
      iarg += 2;
    } else if (args.is(iarg, "bar")) {
      bar_x_ = args.number(iarg + 1, "bar");
      iarg += 2;
    } else if (args.is(iarg, "duration")) {
      duration_ = args.number(iarg + 1, "duration");
      if (!(duration_ > 0.0)) args.fail("duration expects a valve activation time > 0");
      iarg += 2;
    } else if (args.is(iarg, "nozzles")) {
      nozzles_ = static_cast<int>(args.integer(iarg + 1, "nozzles (number of valves)"));
      nozzle_y_lo_ = args.number(iarg + 2, "nozzles (y of the bar's first edge)");
      nozzle_y_hi_ = args.number(iarg + 3, "nozzles (y of the bar's last edge)");
      if (nozzles_ < 1 || !(nozzle_y_hi_ > nozzle_y_lo_))
        args.fail("nozzles expects N >= 1 and y_lo < y_hi");
      nozzles_given = true;
      iarg += 4;
    } else if (args.is(iarg, "flush")) {
      flush_every_ = args.steps(iarg + 1, "flush");
      iarg += 2;
    } else if (args.is(iarg, "noise")) {
      if (model_ != Model::LineScan) {
        args.fail("keyword 'noise' is the line-scan camera's centroid error; idealcv is exact by definition");
      }
      linescan_error_ = args.centroid_error(iarg + 1);
      iarg += 3;
    } else if (args.is(iarg, "reject_types")) {
      iarg = colours_.parse(lmp, kStyle, narg, arg, iarg);
    } else {
      args.unknown_keyword(iarg);
    }
  }
  if (filename.empty()) args.fail("expects the keyword 'file FILE' (every prediction is written there)");
  if (!(bar_x_ > belt_end_x_)) args.fail("the bar must lie downstream of the belt end (bar > belt_end)");
  if (nozzles_given && !actuator_id_.empty())
    args.fail("nozzles and actuator exclude each other: with an actuator, its valves decide the nozzle");

  if (!speed_file.empty()) linescan_speed_ = read_linescan_speed(speed_file);

  vector_flag = 1;
  size_vector = 2;
  global_freq = 1;
  extvector = 1;

  step_ = std::make_unique<StepCrossings>(0, std::vector<double>{belt_end_x_});
  file_ = std::make_unique<RootCsvFile>(lmp, kStyle, filename, kHeader);
}

FixSorterPredict::~FixSorterPredict() { flush(); }

// v_pr = the mean belt-end velocity of all bodies in a preliminary run (DESIGN §4), read on rank 0.
double FixSorterPredict::read_linescan_speed(const std::string &path) {
  double speed = 0.0;
  std::string problem;
  if (comm->me == 0) {
    try {
      const BeltEndSpeed measured = mean_crossing_speed(path, belt_end_x_);
      speed = measured.mean_vx;
      if (!(speed > 0.0)) problem = path + ": the mean belt-end speed is " + std::to_string(speed) + ", not > 0";
      else if (screen)
        std::fprintf(screen, "sorter/predict %s: line-scan speed v_pr = %.9g m/s from %ld bodies in %s\n", id, speed,
                     measured.bodies, path.c_str());
    } catch (const CrossingsFileError &e) {
      problem = e.what();
    }
  }
  problem = broadcast_text(world, problem);
  if (!problem.empty()) error->all(FLERR, ("Fix sorter/predict: linescan from " + problem).c_str());
  MPI_Bcast(&speed, 1, MPI_DOUBLE, 0, world);
  return speed;
}

int FixSorterPredict::setmask() { return POST_FORCE | END_OF_STEP; }

void FixSorterPredict::init() {
  StepCrossings::check_scene(lmp, kStyle);
  bodies_.init();
  actuator_ = nullptr;
  if (actuator_id_.empty()) return;
  const int index = modify->find_fix(actuator_id_.c_str());
  if (index < 0)
    error->all(FLERR, ("Fix sorter/predict: actuator " + actuator_id_ + " is not a fix ID of this run").c_str());
  actuator_ = dynamic_cast<ValveActuator *>(modify->fix[index]);
  if (!actuator_)
    error->all(FLERR, ("Fix sorter/predict: actuator " + actuator_id_ + " (fix " + modify->fix[index]->style +
                       ") does not drive valves; use a sorter/nozzlebar fix")
                          .c_str());
}

void FixSorterPredict::post_force(int) {
  bodies_.update(igroup != 0);  // a clump's group needs its spheres; group all does not
  step_->detect(bodies_, groupbit, update->dt, update->get_cur_time());
}

void FixSorterPredict::end_of_step() {
  for (const PlaneCrossing &c : step_->complete(lmp, bodies_))
    if (c.direction > 0) predict(c.body, c.t, c.x, c.v);
  if (update->ntimestep % flush_every_ == 0) flush();
}

int FixSorterPredict::nozzle_at(double y) const {
  if (actuator_) return actuator_->valve_at(y);
  const double pitch = (nozzle_y_hi_ - nozzle_y_lo_) / nozzles_;
  const double index = std::floor((y - nozzle_y_lo_) / pitch);
  return static_cast<int>(std::min(std::max(index, 0.0), static_cast<double>(nozzles_ - 1)));
}

// DESIGN §4, with the belt end at x = belt_end and the bar at x = bar:
//   line scan: t = t0 + (bar - belt_end) / v_pr,  y = y0
//   ideal CV:  t = t0 + (bar - belt_end) / vx,    y = y0 + vy (bar - belt_end) / vx
// The line-scan camera sees (t0, y0) with its centroid error (dx, dy): its image rows are lines
// of the belt at v_pr, so a centroid dx downstream of the body's is a crossing dx / v_pr earlier.
void FixSorterPredict::predict(const BodyState &body, double t0, const double *x0, const double *v0) {
  const double distance = bar_x_ - belt_end_x_;
  double t_bar = 0.0, y_bar = 0.0;
  double t_seen = t0, y_seen = x0[1];
  if (model_ == Model::LineScan) {
    const std::array<double, 2> offset = linescan_error_.offset(t0, body.tag);
    t_seen = t0 - offset[0] / linescan_speed_;
    y_seen = x0[1] + offset[1];
    t_bar = t_seen + distance / linescan_speed_;
    y_bar = y_seen;
  } else {
    if (!(v0[0] > 0.0)) return;  // cannot happen for a forward crossing; no straight line to the bar
    const double flight = distance / v0[0];
    t_bar = t0 + flight;
    y_bar = x0[1] + v0[1] * flight;
  }
  const int colour = colours_.colour_class(body.type);
  const int nozzle = nozzle_at(y_bar);
  const double t_open = t_bar - 0.5 * duration_, t_close = t_bar + 0.5 * duration_;
  const bool schedule = actuator_ && colour == 1;
  if (schedule) {
    actuator_->schedule_opening(nozzle, t_open, t_close);
    targeted_.insert({body.clump, body.tag});
  }
  counts_[0] += 1.0;
  counts_[1] += schedule ? 1.0 : 0.0;

  double row[kRowWidth];
  row[kModel] = model_ == Model::LineScan ? 0 : 1;
  row[kId] = body.tag;
  row[kClump] = body.clump ? 1 : 0;
  row[kColour] = colour;
  row[kTExit] = t_seen;
  row[kXExit] = x0[0];
  row[kYExit] = y_seen;
  row[kVx] = v0[0];
  row[kVy] = v0[1];
  row[kTBar] = t_bar;
  row[kYBar] = y_bar;
  row[kNozzle] = nozzle;
  row[kTOpen] = t_open;
  row[kTClose] = t_close;
  row[kScheduled] = schedule ? 1 : 0;
  rows_.insert(rows_.end(), row, row + kRowWidth);
}

void FixSorterPredict::post_run() { flush(); }

void FixSorterPredict::flush() {
  std::vector<double> all = gather_rows(world, rows_);
  rows_.clear();
  FILE *out = file_->stream();
  if (!out || all.empty()) return;
  sort_rows(all, kRowWidth, {kTExit, kClump, kId});
  for (std::size_t r = 0; r < all.size(); r += kRowWidth) {
    const double *row = &all[r];
    std::fprintf(out, "%s,%.0f,%.0f,%.0f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.0f,%.9f,%.9f,%.0f\n",
                 row[kModel] == 0 ? "linescan" : "idealcv", row[kId], row[kClump], row[kColour], row[kTExit],
                 row[kXExit], row[kYExit], row[kVx], row[kVy], row[kTBar], row[kYBar], row[kNozzle], row[kTOpen],
                 row[kTClose], row[kScheduled]);
  }
  std::fflush(out);
}

// f_ID[1]: predictions made so far, f_ID[2]: valve openings scheduled (all ranks).
double FixSorterPredict::compute_vector(int n) {
  double total[2];
  MPI_Allreduce(counts_, total, 2, MPI_DOUBLE, MPI_SUM, world);
  return total[n];
}

}  // namespace LAMMPS_NS
