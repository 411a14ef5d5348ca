// SPDX-License-Identifier: GPL-3.0-or-later
#include "fix_sorter_predict.h"

#include "crossings_file.h"
#include "fix_args.h"
#include "gather_rows.h"
#include "restart_state.h"
#include "valve_actuator.h"

#include "comm.h"
#include "error.h"
#include "modify.h"
#include "update.h"

#include <mpi.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <optional>
#include <stdexcept>
#include <string>

namespace LAMMPS_NS {

using namespace FixConst;

namespace {

constexpr const char *kStyle = "sorter/predict";
constexpr std::int64_t kStateVersion = 1;
constexpr const char *kHeader =
    "model,id,clump,color,t_exit,x_exit,y_exit,vx,vy,t_bar,y_bar,nozzle,t_open,t_close,scheduled,neighbor";

enum Column { kModel, kId, kClump, kColour, kTExit, kXExit, kYExit, kVx, kVy, kTBar, kYBar, kNozzle, kTOpen, kTClose,
              kScheduled, kNeighbour, kRowWidth };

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
  bool nozzles_given = false, bar_given = false;
  // Conventions, not the scene: the belt ends at x = 0, the jets blow vertically unless told, the
  // line scan's bodies leave the belt at its plane. The bar and the valves are the scene's.
  flight_.belt_end_x = 0.0;
  flight_.jets.z = 0.0;
  flight_.jets.dir_x = 0.0;
  flight_.jets.dir_z = 1.0;
  flight_.release_z = 0.0;
  while (iarg < narg) {
    if (args.is(iarg, "file")) {
      filename = args.text(iarg + 1, "file", "a file name");
      iarg += 2;
    } else if (args.is(iarg, "actuator")) {
      actuator_id_ = args.text(iarg + 1, "actuator", "the ID of a valve fix (sorter/nozzlebar)");
      iarg += 2;
    } else if (args.is(iarg, "belt_end")) {
      flight_.belt_end_x = args.number(iarg + 1, "belt_end");
      iarg += 2;
    } else if (args.is(iarg, "bar")) {
      flight_.jets.x = args.number(iarg + 1, "bar");
      bar_given = true;
      iarg += 2;
    } else if (args.is(iarg, "jets")) {
      flight_.jets.z = args.number(iarg + 1, "jets (the height where the jets' axes meet the mean path at the bar)");
      flight_.jets.dir_x = args.number(iarg + 2, "jets (x component of the jets' direction)");
      flight_.jets.dir_z = args.number(iarg + 3, "jets (z component of the jets' direction)");
      if (!(flight_.jets.dir_z > 0.0)) args.fail("jets expects a direction that blows upwards (DZ > 0)");
      iarg += 4;
    } else if (args.is(iarg, "release_z")) {
      flight_.release_z = args.number(iarg + 1, "release_z");
      release_given_ = true;
      iarg += 2;
    } else if (args.is(iarg, "gravity")) {
      flight_.gravity = args.number(iarg + 1, "gravity");
      if (!(flight_.gravity >= 0.0)) args.fail("gravity expects g >= 0 (it acts along -z)");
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
    } else if (args.is(iarg, "neighbor_radius")) {
      neighbour_radius_ = args.number(iarg + 1, "neighbor_radius");
      if (!(neighbour_radius_ >= 0.0)) args.fail("neighbor_radius expects a distance >= 0");
      iarg += 2;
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
  if (bar_given && !(flight_.jets.x > flight_.belt_end_x))
    args.fail("the bar must lie downstream of the belt end (bar > belt_end)");
  if (model_ == Model::LineScan && flight_.jets.dir_x != 0.0 && !release_given_)
    args.fail("linescan with tilted jets expects 'release_z Z': the height at which the mean flight path leaves "
              "the belt, whose crossing of the jets the line scan predicts");
  if (model_ == Model::IdealCV && release_given_)
    args.fail("keyword 'release_z' is the line scan's assumption; idealcv flies from each body's own height");
  if (nozzles_given && !actuator_id_.empty())
    args.fail("nozzles and actuator exclude each other: with an actuator, its valves decide the nozzle");
  if (!bar_given) args.fail("expects the keyword 'bar X': where the jets' axes meet the mean flight path (the scene's)");
  if (!nozzles_given && actuator_id_.empty())
    args.fail("expects 'actuator ID' (the valves of a sorter/nozzlebar) or 'nozzles N YLO YHI' (the scene's valves)");

  try {
    flight_.validate();
  } catch (const std::invalid_argument &e) {
    args.fail((std::string("keywords bar, jets, belt_end, release_z, gravity: ") + e.what()).c_str());
  }
  if (!speed_file.empty()) linescan_speed_ = read_linescan_speed(speed_file);

  vector_flag = 1;
  size_vector = 2;
  global_freq = 1;
  extvector = 1;

  step_ = std::make_unique<StepCrossings>(0, std::vector<double>{flight_.belt_end_x});
  file_ = std::make_unique<RootCsvFile>(lmp, kStyle, filename, kHeader);
  restart_global = 1;
  keep_records(this);
}

FixSorterPredict::~FixSorterPredict() {
  forget_records(this);
  flush();
}

// v_pr = the mean belt-end velocity of all bodies in a preliminary run (the line-scan model), read
// on rank 0.
double FixSorterPredict::read_linescan_speed(const std::string &path) {
  double speed = 0.0;
  std::string problem;
  if (comm->me == 0) {
    try {
      const BeltEndSpeed measured = mean_crossing_speed(path, flight_.belt_end_x);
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
  file_->begin();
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
  check_actuator_jets();
}

// The openings are timed for the plane of the keywords bar and jets: refuse an actuator whose
// jets blow in another one (a hook that moved the bar but not the predictor, say).
void FixSorterPredict::check_actuator_jets() const {
  const std::optional<sorter::tracking::JetPlane> blown = actuator_->jet_plane();
  const sorter::tracking::JetPlane &timed = flight_.jets;
  const auto describe = [](const sorter::tracking::JetPlane &p) {
    char text[160];
    std::snprintf(text, sizeof text, "through x = %.6g, z = %.6g along (%.6g, 0, %.6g)", p.x, p.z, p.dir_x, p.dir_z);
    return std::string(text);
  };
  if (!blown)
    error->all(FLERR, ("Fix sorter/predict: actuator " + actuator_id_ +
                       " is not a bar along y with jets in the x-z plane; the predictors time openings only for such")
                          .c_str());
  const double length = std::hypot(timed.dir_x, timed.dir_z), blown_length = std::hypot(blown->dir_x, blown->dir_z);
  const double sine = (timed.dir_x * blown->dir_z - timed.dir_z * blown->dir_x) / (length * blown_length);
  const double offset = timed.signed_distance(blown->x, blown->z) / length;
  // 10 micrometres and 1e-5 rad: the 6 digits that scripts/make-geometry writes, with room to spare.
  if (std::abs(sine) > 1e-5 || std::abs(offset) > 1e-5)
    error->all(FLERR, ("Fix sorter/predict: the openings are timed for the plane " + describe(timed) +
                       " (keywords bar and jets), but the jets of actuator " + actuator_id_ + " blow in the plane " +
                       describe(*blown) + "; give sorter/predict the jets' height and direction")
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

// Both fly the body from its belt-end crossing to the plane of the jets (docs/separation.md);
// for vertical jets that is the paper's plane x = bar:
//   line scan: the scene's mean flight path at v_pr from release_z: t = t0 + (bar - belt_end) / v_pr
//              for a plane through the path's aim point, y = y0;
//   ideal CV:  the body's own centre and velocity at the belt end, in free fall beyond it.
// The line-scan camera sees (t0, y0) with its centroid error (dx, dy): its image rows are lines
// of the belt at v_pr, so a centroid dx downstream of the body's is a crossing dx / v_pr earlier.
void FixSorterPredict::predict(const BodyState &body, double t0, const double *x0, const double *v0) {
  std::optional<sorter::tracking::FlightState> at;
  double t_seen = t0, y_seen = x0[1];
  if (model_ == Model::LineScan) {
    const std::array<double, 2> offset = linescan_error_.offset(t0, body.tag);
    t_seen = t0 - offset[0] / linescan_speed_;
    y_seen = x0[1] + offset[1];
    at = flight_.meet_jets(t_seen, flight_.belt_end_x, y_seen, linescan_speed_, 0.0);
  } else {
    at = sorter::tracking::meet_jet_plane({t0, x0[0], x0[1], x0[2], v0[0], v0[1], v0[2]}, flight_.jets,
                                          flight_.gravity);
  }
  if (!at) return;  // a path that never meets the jets (a body crossing the belt end backwards, say)
  const double t_bar = at->t, y_bar = at->y;
  const int colour = colours_.colour_class(body.type);
  const int nozzle = nozzle_at(y_bar);
  // The tracker's rule (sorter::tracking::ValveScheduler): a body within neighbor_radius of its
  // valve's border straddles the neighbour's jet too, which opens with its own.
  int neighbour = -1;
  if (neighbour_radius_ > 0.0)
    for (const double y : {y_bar - neighbour_radius_, y_bar + neighbour_radius_})
      if (nozzle_at(y) != nozzle) neighbour = nozzle_at(y);
  const double t_open = t_bar - 0.5 * duration_, t_close = t_bar + 0.5 * duration_;
  const bool schedule = actuator_ && colour == 1;
  if (schedule) {
    actuator_->schedule_opening(nozzle, t_open, t_close);
    if (neighbour >= 0) actuator_->schedule_opening(neighbour, t_open, t_close);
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
  row[kNeighbour] = neighbour;
  rows_.insert(rows_.end(), row, row + kRowWidth);
}

void FixSorterPredict::post_run() { flush(); }

// A checkpoint: the predictions so far are in the file; the state keeps its length, the counts
// and the bodies whose openings were scheduled (for sorter/separation's "ejected"), gathered from
// every rank. The openings themselves are the actuator's state.
void FixSorterPredict::write_restart(FILE *fp) {
  flush();
  const std::int64_t length = file_->checkpoint_length();
  double counts[2];
  MPI_Reduce(counts_, counts, 2, MPI_DOUBLE, MPI_SUM, 0, world);
  std::vector<double> mine;
  for (const auto &body : targeted_) mine.insert(mine.end(), {body.first ? 1.0 : 0.0, static_cast<double>(body.second)});
  const std::vector<double> targeted = gather_rows(world, mine);
  if (comm->me != 0) return;
  StateWriter state(kStyle, kStateVersion);
  state.put(file_->path());
  state.put(length);
  state.put(counts[0]);
  state.put(counts[1]);
  state.put(targeted);
  state.write(fp);
}

// Rank 0 takes the counts and the targeted bodies (sums and unions over the ranks stay right).
void FixSorterPredict::restart(char *buffer) {
  std::string path;
  std::int64_t length = 0;
  double counts[2] = {0.0, 0.0};
  std::vector<double> targeted;
  read_state(lmp, buffer, kStyle, kStateVersion, [&](StateReader &state) {
    path = state.text();
    length = state.integer();
    counts[0] = state.real();
    counts[1] = state.real();
    targeted = state.reals();
    if (targeted.size() % 2 != 0) throw DamagedState{"its list of targeted bodies has an odd length"};
  });
  if (!continues_record(lmp, kStyle, id, path, file_->path())) return;
  file_->continue_at(length);
  if (comm->me != 0) return;
  counts_[0] = counts[0];
  counts_[1] = counts[1];
  for (std::size_t k = 0; k < targeted.size(); k += 2)
    targeted_.insert({targeted[k] != 0.0, static_cast<int>(targeted[k + 1])});
}

void FixSorterPredict::write_held_records(bool all_ranks) {
  if (all_ranks) flush();
  file_->mark_ended_early(all_ranks);
}

void FixSorterPredict::flush() {
  std::vector<double> all = gather_rows(world, rows_);
  rows_.clear();
  sort_rows(all, kRowWidth, {kTExit, kClump, kId});
  for (std::size_t r = 0; r < all.size(); r += kRowWidth) {
    const double *row = &all[r];
    file_->print("%s,%.0f,%.0f,%.0f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.0f,%.9f,%.9f,%.0f,%.0f\n",
                 row[kModel] == 0 ? "linescan" : "idealcv", row[kId], row[kClump], row[kColour], row[kTExit],
                 row[kXExit], row[kYExit], row[kVx], row[kVy], row[kTBar], row[kYBar], row[kNozzle], row[kTOpen],
                 row[kTClose], row[kScheduled], row[kNeighbour]);
  }
  file_->flush();
}

// f_ID[1]: predictions made so far, f_ID[2]: valve openings scheduled (all ranks).
double FixSorterPredict::compute_vector(int n) {
  double total[2];
  MPI_Allreduce(counts_, total, 2, MPI_DOUBLE, MPI_SUM, world);
  return total[n];
}

}  // namespace LAMMPS_NS
