// SPDX-License-Identifier: GPL-3.0-or-later
#include "fix_sorter_crossings.h"

#include "fix_args.h"
#include "gather_rows.h"
#include "restart_state.h"
#include "root_csv_file.h"

#include "comm.h"
#include "update.h"

#include <memory>
#include <string>

namespace LAMMPS_NS {

using namespace FixConst;

namespace {

constexpr const char *kStyle = "sorter/crossings";
constexpr std::int64_t kStateVersion = 1;

// Columns of a buffered row (and the CSV, where plane becomes the coordinate).
enum Column { kId, kClump, kType, kColour, kPlane, kDirection, kT, kX, kY, kZ, kVx, kVy, kVz, kRowWidth };

}  // namespace

FixSorterCrossings::FixSorterCrossings(LAMMPS *lammps, int narg, char **arg)
    : Fix(lammps, narg, arg), bodies_(lammps) {
  FixArgs args(lmp, kStyle, narg, arg);
  std::string filename;
  int iarg = 3;
  args.require(iarg, "dimension", "x, y or z");
  if (args.is(iarg, "x")) dim_ = 0;
  else if (args.is(iarg, "y")) dim_ = 1;
  else if (args.is(iarg, "z")) dim_ = 2;
  else args.fail((std::string("expects the dimension x, y or z, got '") + arg[iarg] + "'").c_str());
  ++iarg;
  while (iarg < narg && FixArgs::is_number(arg[iarg])) planes_.push_back(args.number(iarg++, "plane"));
  if (planes_.empty()) args.fail("expects at least one plane coordinate after the dimension");

  while (iarg < narg) {
    if (args.is(iarg, "file")) {
      filename = args.text(iarg + 1, "file", "a file name");
      iarg += 2;
    } else if (args.is(iarg, "jets")) {
      sorter::tracking::JetPlane jet;
      jet.x = args.number(iarg + 1, "jets (x where the jets' axes meet the mean flight path)");
      jet.z = args.number(iarg + 2, "jets (the height there)");
      jet.dir_x = args.number(iarg + 3, "jets (x component of the jets' direction)");
      jet.dir_z = args.number(iarg + 4, "jets (z component of the jets' direction)");
      if (!(jet.dir_z > 0.0)) args.fail("jets expects a direction that blows upwards (DZ > 0)");
      jets_.push_back(jet);
      iarg += 5;
    } else if (args.is(iarg, "flush")) {
      flush_every_ = args.steps(iarg + 1, "flush");
      iarg += 2;
    } else if (args.is(iarg, "reject_types")) {
      iarg = colours_.parse(lmp, kStyle, narg, arg, iarg);
    } else {
      args.unknown_keyword(iarg);
    }
  }
  if (filename.empty()) args.fail("expects the keyword 'file FILE'");

  step_ = std::make_unique<StepCrossings>(dim_, planes_, jets_);
  file_ = std::make_unique<RootCsvFile>(lmp, kStyle, filename, "id,clump,type,color,dim,plane,direction,t,x,y,z,vx,vy,vz");
  restart_global = 1;
  keep_records(this);
}

FixSorterCrossings::~FixSorterCrossings() {
  forget_records(this);
  flush();  // collective: every rank deletes its fixes (unfix, clear, end of input)
}

int FixSorterCrossings::setmask() { return POST_FORCE | END_OF_STEP; }

void FixSorterCrossings::init() {
  StepCrossings::check_scene(lmp, kStyle);
  bodies_.init();
  file_->begin();
}

void FixSorterCrossings::post_force(int) {
  bodies_.update(igroup != 0);  // a clump's group needs its spheres; group all does not
  step_->detect(bodies_, groupbit, update->dt, update->get_cur_time());
}

void FixSorterCrossings::end_of_step() {
  for (const PlaneCrossing &c : step_->complete(lmp, bodies_)) {
    const BodyState &b = c.body;
    double row[kRowWidth];
    row[kId] = b.tag;
    row[kClump] = b.clump ? 1 : 0;
    row[kType] = b.type;
    row[kColour] = colours_.colour_class(b.type);
    row[kPlane] = c.plane;
    row[kDirection] = c.direction;
    row[kT] = c.t;
    for (int k = 0; k < 3; ++k) {
      row[kX + k] = c.x[k];
      row[kVx + k] = c.v[k];
    }
    rows_.insert(rows_.end(), row, row + kRowWidth);
  }
  if (update->ntimestep % flush_every_ == 0) flush();
}

void FixSorterCrossings::post_run() { flush(); }

// A checkpoint: every crossing so far is in the file, whose length the state keeps (a crossing's
// position and velocity need nothing of earlier steps, see step_crossings.h).
void FixSorterCrossings::write_restart(FILE *fp) {
  flush();
  const std::int64_t length = file_->checkpoint_length();
  if (comm->me != 0) return;
  StateWriter state(kStyle, kStateVersion);
  state.put(file_->path());
  state.put(length);
  state.write(fp);
}

void FixSorterCrossings::restart(char *buffer) {
  std::string path;
  std::int64_t length = 0;
  read_state(lmp, buffer, kStyle, kStateVersion, [&](StateReader &state) {
    path = state.text();
    length = state.integer();
  });
  if (continues_record(lmp, kStyle, id, path, file_->path())) file_->continue_at(length);
}

void FixSorterCrossings::write_held_records(bool all_ranks) {
  if (all_ranks) flush();
  file_->mark_ended_early(all_ranks);
}

void FixSorterCrossings::flush() {
  std::vector<double> all = gather_rows(world, rows_);
  rows_.clear();
  sort_rows(all, kRowWidth, {kT, kClump, kId, kPlane});
  static const char *const dims[] = {"x", "y", "z"};
  for (std::size_t r = 0; r < all.size(); r += kRowWidth) {
    const double *row = &all[r];
    // A jets' plane is written as dim "jets" at the x where its axes meet the mean flight path.
    const std::size_t plane = static_cast<std::size_t>(row[kPlane]);
    const bool jet = plane >= planes_.size();
    file_->print("%.0f,%.0f,%.0f,%.0f,%s,%.9g,%+.0f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f\n", row[kId], row[kClump],
                 row[kType], row[kColour], jet ? "jets" : dims[dim_], jet ? jets_[plane - planes_.size()].x : planes_[plane],
                 row[kDirection], row[kT], row[kX], row[kY], row[kZ], row[kVx], row[kVy], row[kVz]);
  }
  file_->flush();
}

}  // namespace LAMMPS_NS
