// SPDX-License-Identifier: GPL-3.0-or-later
#include "fix_sorter_crossings.h"

#include "fix_args.h"
#include "gather_rows.h"

#include "comm.h"
#include "error.h"
#include "update.h"

#include <cstring>
#include <map>
#include <utility>

namespace LAMMPS_NS {

using namespace FixConst;

namespace {

constexpr const char *kStyle = "sorter/crossings";

// Columns of a buffered row (and the CSV, where plane becomes the coordinate).
enum Column { kId, kClump, kType, kColour, kPlane, kDirection, kT, kX, kY, kZ, kVx, kVy, kVz, kRowWidth };

}  // namespace

FixSorterCrossings::FixSorterCrossings(LAMMPS *lammps, int narg, char **arg)
    : Fix(lammps, narg, arg), bodies_(lammps) {
  FixArgs args(lmp, kStyle, narg, arg);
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
      args.require(iarg + 1, "file", "a file name");
      filename_ = arg[iarg + 1];
      iarg += 2;
    } else if (args.is(iarg, "flush")) {
      const long every = args.integer(iarg + 1, "flush");
      if (every < 1) args.fail("flush expects a number of steps >= 1");
      flush_every_ = static_cast<int>(every);
      iarg += 2;
    } else if (args.is(iarg, "reject_types")) {
      iarg = colours_.parse(lmp, kStyle, narg, arg, iarg);
    } else {
      args.unknown_keyword(iarg);
    }
  }
  if (filename_.empty()) args.fail("expects the keyword 'file FILE'");

  if (comm->me == 0) {
    file_ = std::fopen(filename_.c_str(), "w");
    if (!file_) error->one(FLERR, (std::string("Fix sorter/crossings: cannot open ") + filename_ + " for writing").c_str());
    std::fprintf(file_, "id,clump,type,color,dim,plane,direction,t,x,y,z,vx,vy,vz\n");
    std::fflush(file_);
  }
}

FixSorterCrossings::~FixSorterCrossings() {
  flush();  // collective: every rank deletes its fixes (unfix, clear, end of input)
  if (file_) std::fclose(file_);
}

int FixSorterCrossings::setmask() { return POST_FORCE | END_OF_STEP; }

void FixSorterCrossings::init() { bodies_.init(); }

void FixSorterCrossings::post_force(int) {
  // Positions are at t + dt here and velocities at t + dt/2, so the Verlet step started at
  // x - dt v exactly (for fix nve/sphere and fix multisphere alike).
  bodies_.update();
  const double dt = update->dt;
  step_start_.resize(bodies_.size());
  for (int i = 0; i < bodies_.size(); ++i) {
    const BodyState &b = bodies_[i];
    StepStart &s = step_start_[i];
    s.tag = b.tag;
    s.clump = b.clump;
    for (int k = 0; k < 3; ++k) {
      s.x[k] = b.x[k] - dt * b.v[k];
      s.v_half[k] = b.v[k];
    }
  }
}

void FixSorterCrossings::end_of_step() {
  bodies_.update();
  const double dt = update->dt;
  const double t1 = update->get_cur_time();

  // Bodies keep their order between post_force and end_of_step (no exchange in between); look
  // up by tag only if that ever fails.
  std::map<std::pair<bool, int>, int> by_tag;
  auto start_of = [&](int i) -> const StepStart * {
    const BodyState &b = bodies_[i];
    if (i < static_cast<int>(step_start_.size()) && step_start_[i].tag == b.tag && step_start_[i].clump == b.clump)
      return &step_start_[i];
    if (by_tag.empty())
      for (int j = 0; j < static_cast<int>(step_start_.size()); ++j) by_tag[{step_start_[j].clump, step_start_[j].tag}] = j;
    const auto it = by_tag.find({b.clump, b.tag});
    return it == by_tag.end() ? nullptr : &step_start_[it->second];
  };

  for (int i = 0; i < bodies_.size(); ++i) {
    const BodyState &b = bodies_[i];
    if (!(b.mask & groupbit)) continue;
    const StepStart *s = start_of(i);
    if (!s) continue;  // inserted during this step
    for (int p = 0; p < static_cast<int>(planes_.size()); ++p) {
      const double before = s->x[dim_] - planes_[p];
      const double after = b.x[dim_] - planes_[p];
      if ((before < 0.0) == (after < 0.0)) continue;
      // Linear in the step (error of order |a| dt^2); the velocity at the step's start follows
      // from the mid-step and end velocities for a uniform acceleration within the step.
      const double f = before / (before - after);
      double row[kRowWidth];
      row[kId] = b.tag;
      row[kClump] = b.clump ? 1 : 0;
      row[kType] = b.type;
      row[kColour] = colours_.colour_class(b.type);
      row[kPlane] = p;
      row[kDirection] = after >= 0.0 ? 1 : -1;
      row[kT] = t1 - (1.0 - f) * dt;
      for (int k = 0; k < 3; ++k) {
        const double v0 = 2.0 * s->v_half[k] - b.v[k];
        row[kX + k] = s->x[k] + f * (b.x[k] - s->x[k]);
        row[kVx + k] = v0 + f * (b.v[k] - v0);
      }
      row[kX + dim_] = planes_[p];
      rows_.insert(rows_.end(), row, row + kRowWidth);
    }
  }

  if (update->ntimestep % flush_every_ == 0) flush();
}

void FixSorterCrossings::post_run() { flush(); }

void FixSorterCrossings::flush() {
  std::vector<double> all = gather_rows(world, rows_);
  rows_.clear();
  if (comm->me != 0 || all.empty()) return;
  sort_rows(all, kRowWidth, {kT, kClump, kId, kPlane});
  static const char dims[] = "xyz";
  for (std::size_t r = 0; r < all.size(); r += kRowWidth) {
    const double *row = &all[r];
    std::fprintf(file_, "%.0f,%.0f,%.0f,%.0f,%c,%.9g,%+.0f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f\n", row[kId],
                 row[kClump], row[kType], row[kColour], dims[dim_], planes_[static_cast<std::size_t>(row[kPlane])],
                 row[kDirection], row[kT], row[kX], row[kY], row[kZ], row[kVx], row[kVy], row[kVz]);
  }
  std::fflush(file_);
}

}  // namespace LAMMPS_NS
