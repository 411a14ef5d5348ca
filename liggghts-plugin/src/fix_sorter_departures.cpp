// SPDX-License-Identifier: GPL-3.0-or-later
#include "fix_sorter_departures.h"

#include "departure_record.h"
#include "fix_args.h"
#include "gather_rows.h"

#include "comm.h"
#include "error.h"
#include "fix_multisphere.h"
#include "modify.h"
#include "multisphere.h"
#include "update.h"

#include <mpi.h>

#include <string>

namespace LAMMPS_NS {

using namespace FixConst;

namespace {

constexpr const char *kStyle = "sorter/departures";
}  // namespace

FixSorterDepartures::FixSorterDepartures(LAMMPS *lammps, int narg, char **arg) : Fix(lammps, narg, arg) {
  FixArgs args(lmp, kStyle, narg, arg);
  std::string filename;
  int iarg = 3;
  args.require(iarg, "the plane", "x X");
  if (!args.is(iarg, "x")) args.fail((std::string("expects the plane 'x X', got '") + arg[iarg] + "'").c_str());
  plane_x_ = args.number(iarg + 1, "x (the departure plane)");
  iarg += 2;
  while (iarg < narg) {
    if (args.is(iarg, "file")) {
      filename = args.text(iarg + 1, "file", "a file name");
      iarg += 2;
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
  scalar_flag = 1;
  global_freq = 1;
  extscalar = 1;
  file_ = std::make_unique<RootCsvFile>(lmp, kStyle, filename, kDepartureHeader);
  keep_records(this);
}

FixSorterDepartures::~FixSorterDepartures() {
  forget_records(this);
  flush();
}

int FixSorterDepartures::setmask() { return POST_INTEGRATE | END_OF_STEP; }

void FixSorterDepartures::init() {
  multisphere_ = dynamic_cast<FixMultisphere *>(modify->find_fix_style("multisphere", 0));
  if (!multisphere_)
    error->all(FLERR, "Fix sorter/departures: records multi-sphere bodies; this scene has no fix multisphere");
}

// Right after the position update of the step: x at t, v and angmom at t - dt/2, the quaternion
// at t. The step began at x - dt v, so a body departs in the step that takes its centre across.
void FixSorterDepartures::post_integrate() {
  Multisphere &ms = multisphere_->data();
  ScalarContainer<int> *clump_types = ms.prop().getElementProperty<ScalarContainer<int>>("clumptype");
  const double dt = update->dt;
  for (int ib = 0; ib < ms.n_body(); ++ib) {
    Departure d{};
    ms.xcm(d.x, ib);
    ms.vcm(d.v, ib);
    if (!(d.x[0] >= plane_x_ && d.x[0] - dt * d.v[0] < plane_x_)) continue;
    d.id = ms.tag(ib);
    d.step = update->ntimestep;
    d.t = update->get_cur_time();
    d.clump_type = clump_types ? (*clump_types)(ib) : 0;
    d.type = ms.atomtype(ib);
    d.color = colours_.colour_class(d.type);
    d.mass = ms.mass(ib);
    ms.omega(d.omega, ib);
    ms.angmom(d.angmom, ib);
    ms.quat(d.quat, ib);
    rows_.resize(rows_.size() + kDepartureRowWidth);
    departure_to_row(d, &rows_[rows_.size() - kDepartureRowWidth]);
  }
}

void FixSorterDepartures::end_of_step() {
  if (update->ntimestep % flush_every_ == 0) flush();
}

void FixSorterDepartures::post_run() { flush(); }

void FixSorterDepartures::write_held_records(bool all_ranks) {
  if (all_ranks) flush();
  file_->mark_ended_early(all_ranks);
}

void FixSorterDepartures::flush() {
  std::vector<double> all = gather_rows(world, rows_);
  rows_.clear();
  sort_rows(all, kDepartureRowWidth, {1, 0});  // step, id
  for (std::size_t r = 0; r < all.size(); r += kDepartureRowWidth) {
    const Departure d = departure_from_row(&all[r]);
    if (!written_.insert(d.id).second) continue;  // back over the plane and out again: departs once
    file_->print("%s", departure_line(d).c_str());
    departed_ += 1.0;
  }
  file_->flush();
}

// Bodies departed so far (written at the last flush).
double FixSorterDepartures::compute_scalar() {
  double total = departed_;
  MPI_Bcast(&total, 1, MPI_DOUBLE, 0, world);
  return total;
}

}  // namespace LAMMPS_NS
