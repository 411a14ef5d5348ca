// SPDX-License-Identifier: GPL-3.0-or-later
#include "fix_sorter_release.h"

#include "fix_args.h"
#include "gather_rows.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix_multisphere.h"
#include "fix_template_multisphere.h"
#include "math_extra.h"
#include "modify.h"
#include "multisphere.h"
#include "particleToInsert_multisphere.h"
#include "update.h"

#include <mpi.h>

#include <cmath>
#include <string>

namespace LAMMPS_NS {

using namespace FixConst;

namespace {

constexpr const char *kStyle = "sorter/release";

}  // namespace

FixSorterRelease::FixSorterRelease(LAMMPS *lammps, int narg, char **arg) : Fix(lammps, narg, arg) {
  FixArgs args(lmp, kStyle, narg, arg);
  std::string filename, map_name;
  int iarg = 3;
  while (iarg < narg) {
    if (args.is(iarg, "file")) {
      filename = args.text(iarg + 1, "file", "the CSV of a fix sorter/departures");
      iarg += 2;
    } else if (args.is(iarg, "map")) {
      map_name = args.text(iarg + 1, "map", "a file name");
      iarg += 2;
    } else {
      args.unknown_keyword(iarg);
    }
  }
  if (filename.empty()) args.fail("expects the keyword 'file FILE' (a fix sorter/departures record)");
  if (update->first_update)
    args.fail("must be defined before the first run: it starts the run's clock at the record's first step");
  load(filename);
  if (!map_name.empty()) map_file_ = std::make_unique<RootCsvFile>(lmp, kStyle, map_name, "id,source_id,step,t");
  start_clock();
  force_reneighbor = 1;
  schedule_next();
  vector_flag = 1;
  size_vector = 2;
  global_freq = 1;
  extvector = 1;
  keep_records(this);
}

FixSorterRelease::~FixSorterRelease() {
  forget_records(this);
  flush_map();
}

int FixSorterRelease::setmask() { return PRE_EXCHANGE; }

// Rank 0 reads the record, every rank gets it.
void FixSorterRelease::load(const std::string &path) {
  std::string problem;
  std::vector<double> flat;
  if (comm->me == 0) {
    try {
      for (const Departure &d : read_departures(path)) {
        flat.resize(flat.size() + kDepartureRowWidth);
        departure_to_row(d, &flat[flat.size() - kDepartureRowWidth]);
      }
      if (flat.empty()) problem = path + ": no departure in the record: nothing to release";
    } catch (const DepartureRecordError &e) {
      problem = e.what();
    }
  }
  problem = broadcast_text(world, problem);
  if (!problem.empty()) error->all(FLERR, ("Fix sorter/release: " + problem).c_str());
  long size = static_cast<long>(flat.size());
  MPI_Bcast(&size, 1, MPI_LONG, 0, world);
  flat.resize(static_cast<std::size_t>(size));
  MPI_Bcast(flat.data(), static_cast<int>(size), MPI_DOUBLE, 0, world);
  for (std::size_t r = 0; r < flat.size(); r += kDepartureRowWidth) record_.push_back(departure_from_row(&flat[r]));
}

// The belt stage's clock: one step before the first departure, at that step's time. Every later
// departure must then fall on its own step's time, or the time steps differ.
void FixSorterRelease::start_clock() {
  const Departure &first = record_.front();
  const double dt = update->dt;
  update->reset_timestep(static_cast<bigint>(first.step - 1));
  update->atime = first.t - dt;
  update->atimestep = update->ntimestep;
  for (const Departure &d : record_) {
    const double here = first.t + static_cast<double>(d.step - first.step) * dt;
    if (std::fabs(here - d.t) > 1e-9 + 1e-12 * std::fabs(d.t))
      error->all(FLERR, ("Fix sorter/release: body " + std::to_string(d.id) + " departed at step " +
                         std::to_string(d.step) + ", t = " + std::to_string(d.t) + " s, which is t = " +
                         std::to_string(here) + " s at this run's time step " + std::to_string(dt) +
                         " s: give the flight stage the belt stage's time step")
                            .c_str());
  }
}

void FixSorterRelease::init() {
  multisphere_ = dynamic_cast<FixMultisphere *>(modify->find_fix_style("multisphere", 0));
  if (!multisphere_)
    error->all(FLERR, "Fix sorter/release: releases multi-sphere bodies; define fix multisphere after this fix");
  if (modify->find_fix(id) > modify->find_fix(multisphere_->id))
    error->all(FLERR, "Fix sorter/release: must be defined before fix multisphere (as fix insert/* are), so that "
                      "the bodies it inserts are set up in the same step");
  if (atom->map_style == 0)
    error->all(FLERR, "Fix sorter/release: needs an atom map ('atom_modify map array')");
  templates_.clear();
  for (int i = 0; i < modify->nfix; ++i) {
    auto *t = dynamic_cast<FixTemplateMultisphere *>(modify->fix[i]);
    if (t) templates_[t->type()] = t;
  }
  for (const Departure &d : record_)
    if (!templates_.count(d.clump_type))
      error->all(FLERR, ("Fix sorter/release: body " + std::to_string(d.id) + " is of clump type " +
                         std::to_string(d.clump_type) +
                         ", and no particletemplate/multisphere of this run has that type: define the belt "
                         "stage's templates")
                            .c_str());
  if (next_ < record_.size() && record_[next_].step <= update->ntimestep)
    error->all(FLERR, ("Fix sorter/release: the run is at step " + std::to_string(update->ntimestep) +
                       ", past the departure of body " + std::to_string(record_[next_].id) + " at step " +
                       std::to_string(record_[next_].step))
                          .c_str());
}

void FixSorterRelease::schedule_next() { next_reneighbor = next_ < record_.size() ? record_[next_].step : -1; }

void FixSorterRelease::pre_exchange() {
  if (next_ >= record_.size() || update->ntimestep != record_[next_].step) return;
  release_due();
  schedule_next();
}

// Inserts the bodies that departed at this step, each on the rank whose subdomain holds its centre,
// as fix insert/* do: atoms and bodies created, tags extended, then fix multisphere sets them up.
// Their state is then overwritten with the recorded one, bit for bit where the body data allow.
void FixSorterRelease::release_due() {
  Multisphere &ms = multisphere_->data();
  const int bodies_before = ms.n_body();
  std::vector<const Departure *> mine;
  int spheres = 0, due = 0;
  for (; next_ < record_.size() && record_[next_].step == update->ntimestep; ++next_, ++due) {
    const Departure &d = record_[next_];
    double centre[3] = {d.x[0], d.x[1], d.x[2]};
    if (!domain->is_in_subdomain(centre)) continue;
    FixTemplateMultisphere *tmpl = templates_.at(d.clump_type);
    tmpl->randomize_single();
    auto *pti = static_cast<ParticleToInsertMultisphere *>(tmpl->pti);
    if (pti->atom_type != d.type || std::fabs(pti->mass_ins - d.mass) > 1e-9 * d.mass)
      error->one(FLERR, ("Fix sorter/release: body " + std::to_string(d.id) + " departed with atom type " +
                         std::to_string(d.type) + " and mass " + std::to_string(d.mass) + " kg, but template " +
                         tmpl->id + " gives type " + std::to_string(pti->atom_type) + " and mass " +
                         std::to_string(pti->mass_ins) + " kg: define the belt stage's templates and seeds")
                            .c_str());
    pti->groupbit = groupbit;
    double quat[4] = {d.quat[0], d.quat[1], d.quat[2], d.quat[3]};
    MathExtra::q_to_exyz(quat, pti->ex_space, pti->ey_space, pti->ez_space);
    for (int j = 0; j < pti->nparticles; ++j)
      for (int k = 0; k < 3; ++k)
        pti->x_ins[j][k] = d.x[k] + pti->ex_space[k] * pti->displace[j][0] + pti->ey_space[k] * pti->displace[j][1] +
                           pti->ez_space[k] * pti->displace[j][2];
    for (int k = 0; k < 3; ++k) {
      pti->xcm_ins[k] = d.x[k];
      pti->v_ins[k] = d.v[k];
      pti->omega_ins[k] = d.omega[k];
    }
    for (int k = 0; k < 4; ++k) pti->quat_ins[k] = d.quat[k];
    spheres += pti->insert();
    mine.push_back(&d);
  }

  int released_here = static_cast<int>(mine.size()), released_all = 0, spheres_all = 0;
  MPI_Allreduce(&released_here, &released_all, 1, MPI_INT, MPI_SUM, world);
  MPI_Allreduce(&spheres, &spheres_all, 1, MPI_INT, MPI_SUM, world);
  if (released_all != due)
    error->all(FLERR, ("Fix sorter/release: " + std::to_string(due - released_all) + " of the " + std::to_string(due) +
                       " bodies that departed at step " + std::to_string(update->ntimestep) +
                       " lie in no subdomain of this run: its box must hold the departure plane")
                          .c_str());
  atom->tag_extend();
  atom->natoms += spheres_all;
  atom->nghost = 0;
  atom->map_init();
  atom->map_set();
  multisphere_->add_body_finalize();

  // add_body derived the quaternion from the axes and the angular momentum from omega: take the
  // recorded ones, which the integrator continues from.
  auto *quats = ms.prop().getElementProperty<VectorContainer<double, 4>>("quat");
  for (std::size_t k = 0; k < mine.size(); ++k) {
    const int ib = bodies_before + static_cast<int>(k);
    const Departure &d = *mine[k];
    double angmom[3] = {d.angmom[0], d.angmom[1], d.angmom[2]};
    double quat[4] = {d.quat[0], d.quat[1], d.quat[2], d.quat[3]};
    ms.set_angmom_body(ib, angmom);
    if (quats) quats->set(ib, quat);
    if (map_file_) map_rows_.insert(map_rows_.end(), {static_cast<double>(ms.tag(ib)), static_cast<double>(d.id),
                                                      static_cast<double>(d.step), d.t});
  }
  released_ += released_all;
}

void FixSorterRelease::post_run() { flush_map(); }

void FixSorterRelease::write_held_records(bool all_ranks) {
  if (!map_file_) return;
  if (all_ranks) flush_map();
  map_file_->mark_ended_early(all_ranks);
}

void FixSorterRelease::flush_map() {
  if (!map_file_) return;
  std::vector<double> all = gather_rows(world, map_rows_);
  map_rows_.clear();
  sort_rows(all, 4, {0});
  for (std::size_t r = 0; r < all.size(); r += 4)
    map_file_->print("%.0f,%.0f,%.0f,%.17g\n", all[r], all[r + 1], all[r + 2], all[r + 3]);
  map_file_->flush();
}

// f_ID[1]: bodies released so far; f_ID[2]: bodies of the record still to come.
double FixSorterRelease::compute_vector(int n) {
  return n == 0 ? released_ : static_cast<double>(record_.size() - next_);
}

}  // namespace LAMMPS_NS
