// SPDX-License-Identifier: GPL-3.0-or-later
#include "fix_sorter_separation.h"

#include "fix_args.h"
#include "fix_sorter_predict.h"
#include "gather_rows.h"
#include "restart_state.h"
#include "root_csv_file.h"

#include "comm.h"
#include "error.h"
#include "modify.h"
#include "update.h"

#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <utility>

namespace LAMMPS_NS {

using namespace FixConst;

namespace {

constexpr const char *kStyle = "sorter/separation";
constexpr std::int64_t kStateVersion = 1;
constexpr const char *kHeader =
    "id,clump,type,color,mass,compartment,ejected,t_catch,x_catch,y_catch,"
    "t_belt_end,y_belt_end,vx_belt_end,vy_belt_end,t_bar,y_bar";
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A record as gathered to rank 0.
enum Column { kClump, kTag, kType, kMass, kBeltEnd, kBar = kBeltEnd + 4, kCompartment = kBar + 2, kCaught,
              kPresent = kCaught + 3, kTargeted, kRowWidth };

std::int64_t key_of(bool clump, int tag) { return (static_cast<std::int64_t>(clump) << 32) | static_cast<std::uint32_t>(tag); }

// Keeps the earlier of two events of `n` values each whose first value is the time (NaN: none).
void keep_earlier(double *mine, const double *other, int n) {
  if (std::isnan(other[0])) return;
  if (std::isnan(mine[0]) || other[0] < mine[0]) std::copy(other, other + n, mine);
}

// A field after a comma, 9 decimals; NaN (did not happen) stays empty.
void print_value(RootCsvFile &table, double value) {
  table.print(",");
  if (!std::isnan(value)) table.print("%.9f", value);
}

}  // namespace

FixSorterSeparation::FixSorterSeparation(LAMMPS *lammps, int narg, char **arg) : Fix(lammps, narg, arg), bodies_(lammps) {
  FixArgs args(lmp, kStyle, narg, arg);
  bool splitter = false, catch_level = false;
  int iarg = 3;
  while (iarg < narg) {
    if (args.is(iarg, "file")) {
      filename_ = args.text(iarg + 1, "file", "a file name");
      iarg += 2;
    } else if (args.is(iarg, "splitter")) {
      for (int k = 0; k < 3; ++k) splitter_point_[k] = args.number(iarg + 1 + k, "splitter (a point PX PY PZ of the plane)");
      for (int k = 0; k < 3; ++k)
        splitter_normal_[k] = args.number(iarg + 4 + k, "splitter (the normal NX NY NZ towards the reject side)");
      const double length = std::sqrt(splitter_normal_[0] * splitter_normal_[0] + splitter_normal_[1] * splitter_normal_[1] +
                                      splitter_normal_[2] * splitter_normal_[2]);
      if (!(length > 0.0)) args.fail("splitter expects a normal NX NY NZ of non-zero length");
      for (double &n : splitter_normal_) n /= length;
      splitter = true;
      iarg += 7;
    } else if (args.is(iarg, "catch_z")) {
      catch_z_ = args.number(iarg + 1, "catch_z");
      catch_level = true;
      iarg += 2;
    } else if (args.is(iarg, "belt_end")) {
      belt_end_x_ = args.number(iarg + 1, "belt_end");
      iarg += 2;
    } else if (args.is(iarg, "bar")) {
      bar_x_ = args.number(iarg + 1, "bar");
      iarg += 2;
    } else if (args.is(iarg, "predict")) {
      predict_ids_.push_back(args.text(iarg + 1, "predict", "the ID of a sorter/predict fix"));
      iarg += 2;
    } else if (args.is(iarg, "reject_types")) {
      iarg = colours_.parse(lmp, kStyle, narg, arg, iarg);
    } else {
      args.unknown_keyword(iarg);
    }
  }
  if (filename_.empty()) args.fail("expects the keyword 'file FILE'");
  if (!splitter) args.fail("expects the keyword 'splitter PX PY PZ NX NY NZ' (the plane between the compartments)");
  if (!catch_level) args.fail("expects the keyword 'catch_z Z' (the height at which a body has fallen into a compartment)");

  planes_x_ = std::make_unique<StepCrossings>(0, std::vector<double>{belt_end_x_, bar_x_});
  catch_ = std::make_unique<StepCrossings>(2, std::vector<double>{catch_z_});
  // Fails now, not at the end of the run, if not writable. The table is rewritten as a whole (from
  // the restart file's state too, when the run continues a checkpoint), so it may be emptied now.
  RootCsvFile(lmp, kStyle, filename_, kHeader).flush();
  restart_global = 1;
  keep_records(this);
}

FixSorterSeparation::~FixSorterSeparation() { forget_records(this); }

int FixSorterSeparation::setmask() { return POST_FORCE | END_OF_STEP; }

void FixSorterSeparation::init() {
  StepCrossings::check_scene(lmp, kStyle);
  bodies_.init();
  predictors_.clear();
  for (const std::string &predict_id : predict_ids_) {
    const int index = modify->find_fix(predict_id.c_str());
    auto *predictor = index < 0 ? nullptr : dynamic_cast<FixSorterPredict *>(modify->fix[index]);
    if (!predictor)
      error->all(FLERR, ("Fix sorter/separation: predict " + predict_id + " is not the ID of a sorter/predict fix").c_str());
    predictors_.push_back(predictor);
  }
}

FixSorterSeparation::Record &FixSorterSeparation::record_of(const BodyState &b) {
  const auto inserted = records_.try_emplace(key_of(b.clump, b.tag));
  Record &r = inserted.first->second;
  if (inserted.second) {
    r.type = b.type;
    r.mass = b.mass;
    std::fill(r.belt_end, r.belt_end + 4, kNaN);
    std::fill(r.bar, r.bar + 2, kNaN);
    std::fill(r.caught, r.caught + 3, kNaN);
  }
  return r;
}

// Every body must have a record so that one that leaves the simulation uncaught is reported
// lost. New bodies (fix insert, create_atoms) get tags above all existing ones, so between full
// sweeps (at the start of each run and every 1000 steps) only tags above the largest seen are new.
void FixSorterSeparation::register_bodies(bool all) {
  for (const BodyState &b : bodies_.bodies()) {
    int &max_tag = max_tag_seen_[b.clump ? 1 : 0];
    if (!(b.mask & groupbit) || (!all && b.tag <= max_tag)) continue;
    record_of(b);
    if (b.tag > max_tag) max_tag = b.tag;
  }
}

void FixSorterSeparation::setup(int) {
  bodies_.update();
  register_bodies(true);
}

void FixSorterSeparation::post_force(int) {
  bodies_.update(igroup != 0);  // a clump's group needs its spheres; group all does not
  register_bodies(update->ntimestep % 1000 == 0);
  const double dt = update->dt, t_end = update->get_cur_time();
  planes_x_->detect(bodies_, groupbit, dt, t_end);
  catch_->detect(bodies_, groupbit, dt, t_end);
}

void FixSorterSeparation::end_of_step() {
  for (const PlaneCrossing &c : planes_x_->complete(lmp, bodies_)) {
    if (c.direction < 0) continue;
    Record &r = record_of(c.body);
    if (c.plane == 0) {
      const double event[4] = {c.t, c.x[1], c.v[0], c.v[1]};
      keep_earlier(r.belt_end, event, 4);
    } else {
      const double event[2] = {c.t, c.x[1]};
      keep_earlier(r.bar, event, 2);
    }
  }
  for (const PlaneCrossing &c : catch_->complete(lmp, bodies_)) {
    Record &r = record_of(c.body);
    if (c.direction > 0 || r.compartment != kNone) continue;
    double side = 0.0;
    for (int k = 0; k < 3; ++k) side += (c.x[k] - splitter_point_[k]) * splitter_normal_[k];
    r.compartment = side > 0.0 ? kReject : kAccept;
    r.caught[0] = c.t;
    r.caught[1] = c.x[0];
    r.caught[2] = c.x[1];
  }
}

void FixSorterSeparation::post_run() { write(false); }

// A checkpoint: every body's record so far, merged on rank 0. The table itself is rewritten as a
// whole at the end of every run command, so it needs no length.
void FixSorterSeparation::write_restart(FILE *fp) {
  const MergedRecords merged = merged_records();
  int max_tag[2];
  MPI_Reduce(max_tag_seen_, max_tag, 2, MPI_INT, MPI_MAX, 0, world);
  if (comm->me != 0) return;
  std::vector<double> rows;
  rows.reserve(merged.size() * kRowWidth);
  for (const auto &entry : merged) rows.insert(rows.end(), entry.second.begin(), entry.second.end());
  StateWriter state(kStyle, kStateVersion);
  state.put(filename_);
  state.put(static_cast<std::int64_t>(max_tag[0]));
  state.put(static_cast<std::int64_t>(max_tag[1]));
  state.put(rows);
  state.write(fp);
}

// Rank 0 takes the records (the merge at the end joins them with what the other ranks see next).
// A body known only as targeted gets its flag from the predictor's own state.
void FixSorterSeparation::restart(char *buffer) {
  std::string path;
  std::int64_t max_tag[2] = {0, 0};
  std::vector<double> rows;
  read_state(lmp, buffer, kStyle, kStateVersion, [&](StateReader &state) {
    path = state.text();
    max_tag[0] = state.integer();
    max_tag[1] = state.integer();
    rows = state.sparse_reals();
    if (rows.size() % kRowWidth != 0) throw DamagedState{"its records are not rows of " + std::to_string(kRowWidth)};
  });
  if (!continues_record(lmp, kStyle, id, path, filename_)) return;
  max_tag_seen_[0] = static_cast<int>(max_tag[0]);
  max_tag_seen_[1] = static_cast<int>(max_tag[1]);
  if (comm->me != 0) return;
  for (std::size_t k = 0; k < rows.size(); k += kRowWidth) {
    const double *row = &rows[k];
    if (row[kType] < 0) continue;
    Record &r = records_[key_of(row[kClump] != 0.0, static_cast<int>(row[kTag]))];
    r.type = static_cast<int>(row[kType]);
    r.mass = row[kMass];
    std::copy(row + kBeltEnd, row + kBeltEnd + 4, r.belt_end);
    std::copy(row + kBar, row + kBar + 2, r.bar);
    r.compartment = static_cast<int>(row[kCompartment]);
    std::copy(row + kCaught, row + kCaught + 3, r.caught);
  }
}

// The table of a run that stops on an error: as far as the run got, marked. A rank alone cannot
// merge the records of all ranks, and a table whose writing failed is not tried again: either
// leaves the table of the last run as it is.
void FixSorterSeparation::write_held_records(bool all_ranks) {
  if (all_ranks && !writing_) write(true);
}

// Collective: gathers every rank's records to rank 0 and merges them per body (a body that moved
// between ranks has a record on each); empty on the other ranks.
FixSorterSeparation::MergedRecords FixSorterSeparation::merged_records() {
  bodies_.update();
  std::set<std::int64_t> present;
  for (const BodyState &b : bodies_.bodies()) present.insert(key_of(b.clump, b.tag));

  std::vector<double> rows;
  rows.reserve(records_.size() * kRowWidth);
  for (const auto &entry : records_) {
    const bool clump = (entry.first >> 32) != 0;
    const int tag = static_cast<int>(entry.first & 0xffffffff);
    const Record &r = entry.second;
    bool targeted = false;
    for (const FixSorterPredict *p : predictors_) targeted = targeted || p->targeted().count({clump, tag}) > 0;
    double row[kRowWidth];
    row[kClump] = clump ? 1 : 0;
    row[kTag] = tag;
    row[kType] = r.type;
    row[kMass] = r.mass;
    std::copy(r.belt_end, r.belt_end + 4, row + kBeltEnd);
    std::copy(r.bar, r.bar + 2, row + kBar);
    row[kCompartment] = r.compartment;
    std::copy(r.caught, r.caught + 3, row + kCaught);
    row[kPresent] = present.count(entry.first) ? 1 : 0;
    row[kTargeted] = targeted ? 1 : 0;
    rows.insert(rows.end(), row, row + kRowWidth);
  }
  // A predictor may have targeted a body on a rank that holds no record of it (it arrived there
  // later than its tag): send the flag alone, the merge on rank 0 joins it to the record.
  for (const FixSorterPredict *p : predictors_)
    for (const auto &body : p->targeted()) {
      if (records_.count(key_of(body.first, body.second))) continue;
      double row[kRowWidth];
      std::fill(row, row + kRowWidth, kNaN);
      row[kClump] = body.first ? 1 : 0;
      row[kTag] = body.second;
      row[kType] = -1;  // unknown here
      row[kCompartment] = kNone;
      row[kPresent] = present.count(key_of(body.first, body.second)) ? 1 : 0;
      row[kTargeted] = 1;
      rows.insert(rows.end(), row, row + kRowWidth);
    }
  const std::vector<double> all = gather_rows(world, rows);

  MergedRecords merged;
  for (std::size_t r = 0; r < all.size(); r += kRowWidth) {
    const double *row = &all[r];
    auto inserted = merged.try_emplace({static_cast<int>(row[kClump]), static_cast<int>(row[kTag])},
                                       row, row + kRowWidth);
    if (inserted.second) continue;
    double *m = inserted.first->second.data();
    if (m[kType] < 0) {
      m[kType] = row[kType];
      m[kMass] = row[kMass];
    }
    keep_earlier(m + kBeltEnd, row + kBeltEnd, 4);
    keep_earlier(m + kBar, row + kBar, 2);
    if (!std::isnan(row[kCaught]) && (std::isnan(m[kCaught]) || row[kCaught] < m[kCaught])) {
      m[kCompartment] = row[kCompartment];
      std::copy(row + kCaught, row + kCaught + 3, m + kCaught);
    }
    m[kPresent] = std::max(m[kPresent], row[kPresent]);
    m[kTargeted] = std::max(m[kTargeted], row[kTargeted]);
  }
  return merged;
}

// Collective: rewrites the file from the merged records.
void FixSorterSeparation::write(bool ended_early) {
  writing_ = true;
  const MergedRecords merged = merged_records();
  RootCsvFile table(lmp, kStyle, filename_ + ".part", kHeader);
  if (comm->me == 0) {
    for (const auto &entry : merged) {
      const double *m = entry.second.data();
      const int compartment = static_cast<int>(m[kCompartment]);
      const char *where = compartment == kAccept   ? "accept"
                          : compartment == kReject ? "reject"
                          : m[kPresent] > 0        ? "machine"
                                                   : "lost";
      table.print("%d,%d,%.0f,%d,%.12g,%s,", entry.first.second, entry.first.first, m[kType],
                  colours_.colour_class(static_cast<int>(m[kType])), m[kMass], where);
      if (!predictors_.empty()) table.print("%.0f", m[kTargeted]);
      for (int k = 0; k < 3; ++k) print_value(table, m[kCaught + k]);
      for (int k = 0; k < 4; ++k) print_value(table, m[kBeltEnd + k]);
      for (int k = 0; k < 2; ++k) print_value(table, m[kBar + k]);
      table.print("\n");
    }
  }
  if (ended_early) table.mark_ended_early(true);
  table.replace(filename_);
  writing_ = false;
}

}  // namespace LAMMPS_NS
