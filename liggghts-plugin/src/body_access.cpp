// SPDX-License-Identifier: GPL-3.0-or-later
#include "body_access.h"

#include "atom.h"
#include "domain.h"
#include "error.h"
#include "fix_multisphere.h"
#include "fix_property_atom.h"
#include "force.h"
#include "lammps.h"
#include "modify.h"
#include "multisphere.h"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <string>

namespace LAMMPS_NS {

namespace {

void reset_box(BodyState &b) {
  for (int k = 0; k < 3; ++k) {
    b.lo[k] = 1e300;
    b.hi[k] = -1e300;
  }
}

void grow_box(BodyState &b, const double *x, double r) {
  for (int k = 0; k < 3; ++k) {
    b.lo[k] = std::min(b.lo[k], x[k] - r);
    b.hi[k] = std::max(b.hi[k], x[k] + r);
  }
}

}  // namespace

BodyAccess::BodyAccess(LAMMPS *lmp) : lmp_(lmp) {}

void BodyAccess::init() {
  // Prefix match: also finds multisphere/nointegration and the other variants.
  multisphere_ = dynamic_cast<FixMultisphere *>(lmp_->modify->find_fix_style("multisphere", 0));
}

void BodyAccess::update(bool with_spheres) {
  bodies_.clear();
  sphere_offset_.assign(1, 0);
  sphere_index_.clear();
  if (multisphere_) add_clumps(with_spheres);
  add_plain_spheres(with_spheres);
}

void BodyAccess::add_clumps(bool with_spheres) {
  Atom *atom = lmp_->atom;
  Multisphere &ms = multisphere_->data();
  const int nbody = ms.n_body();
  if (!with_spheres) {
    const std::size_t first = bodies_.size();
    bodies_.resize(first + static_cast<std::size_t>(nbody));
    for (int ib = 0; ib < nbody; ++ib) {
      BodyState &b = bodies_[first + static_cast<std::size_t>(ib)];
      b.tag = ms.tag(ib);
      b.clump = true;
      b.ms_index = ib;
      b.type = ms.atomtype(ib);
      b.mask = 1;  // group "all"
      b.mass = ms.mass(ib);
      ms.xcm(b.x, ib);
      ms.vcm(b.v, ib);
      ms.omega(b.omega, ib);
    }
    return;
  }
  const int nall = atom->nlocal + atom->nghost;

  // Bucket the spheres (owned and ghost) by local body; a body's owner sees all its spheres.
  std::vector<int> count(nbody + 1, 0);
  std::vector<int> body_of(nall, -1);
  for (int i = 0; i < nall; ++i) {
    const int tag = multisphere_->belongs_to(i);
    if (tag < 0) continue;
    const int ib = ms.map(tag);
    if (ib < 0 || !lmp_->domain->is_owned_or_first_ghost(i)) continue;
    body_of[i] = ib;
    ++count[ib + 1];
  }
  const int first_offset = sphere_offset_.back();
  std::vector<int> start(nbody + 1, 0);
  for (int ib = 0; ib < nbody; ++ib) start[ib + 1] = start[ib] + count[ib + 1];
  sphere_index_.resize(first_offset + start[nbody]);
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (int i = 0; i < nall; ++i)
    if (body_of[i] >= 0) sphere_index_[first_offset + fill[body_of[i]]++] = i;

  for (int ib = 0; ib < nbody; ++ib) {
    BodyState b{};
    b.tag = ms.tag(ib);
    b.clump = true;
    b.ms_index = ib;
    b.type = ms.atomtype(ib);
    b.mass = ms.mass(ib);
    ms.xcm(b.x, ib);
    ms.vcm(b.v, ib);
    ms.omega(b.omega, ib);
    b.mask = ~0;
    reset_box(b);
    for (int s = start[ib]; s < start[ib + 1]; ++s) {
      const int i = sphere_index_[first_offset + s];
      b.mask &= atom->mask[i];
      grow_box(b, atom->x[i], atom->radius ? atom->radius[i] : 0.0);
    }
    if (start[ib] == start[ib + 1]) b.mask = 0;
    bodies_.push_back(b);
    sphere_offset_.push_back(first_offset + start[ib + 1]);
  }
}

void BodyAccess::add_plain_spheres(bool with_spheres) {
  Atom *atom = lmp_->atom;
  const int nlocal = atom->nlocal;
  // bodies_ keeps its capacity across update() calls, so appending reallocates nothing after the
  // first step; resizing to nlocal instead would clear one record per clump sphere every step.
  bodies_.reserve(bodies_.size() + static_cast<std::size_t>(nlocal));
  sphere_index_.reserve(sphere_index_.size() + static_cast<std::size_t>(nlocal));
  sphere_offset_.reserve(sphere_offset_.size() + static_cast<std::size_t>(nlocal));
  // When a clump leaves the box, fix multisphere removes the body at once and flags its other
  // spheres for deletion: until they are deleted they belong to no body, but are not spheres.
  const FixPropertyAtom *doomed = multisphere_ ? multisphere_->fix_delflag() : nullptr;
  for (int i = 0; i < nlocal; ++i) {
    if (multisphere_ && multisphere_->belongs_to(i) >= 0) continue;
    if (doomed && doomed->vector_atom && doomed->vector_atom[i] != 0.0) continue;
    bodies_.emplace_back();
    BodyState &b = bodies_.back();
    b.tag = atom->tag[i];
    b.clump = false;
    b.ms_index = -1;
    b.type = atom->type[i];
    b.mask = atom->mask[i];
    b.mass = atom->rmass ? atom->rmass[i] : atom->mass[atom->type[i]];
    const double r = atom->radius ? atom->radius[i] : 0.0;
    for (int k = 0; k < 3; ++k) {
      b.x[k] = atom->x[i][k];
      b.v[k] = atom->v[i][k];
      b.omega[k] = atom->omega ? atom->omega[i][k] : 0.0;
      b.lo[k] = b.x[k] - r;
      b.hi[k] = b.x[k] + r;
    }
    if (!with_spheres) continue;
    sphere_index_.push_back(i);
    sphere_offset_.push_back(static_cast<int>(sphere_index_.size()));
  }
}

int ColourClasses::parse(LAMMPS *lmp, const char *fix_style, int narg, char **arg, int iarg) {
  if (iarg >= narg || std::strcmp(arg[iarg], "reject_types") != 0) return iarg;
  const int ntypes = lmp->atom->ntypes;
  std::vector<bool> reject(static_cast<std::size_t>(ntypes) + 1, false);
  int j = iarg + 1;
  for (; j < narg; ++j) {
    char *end = nullptr;
    errno = 0;
    const long type = std::strtol(arg[j], &end, 10);
    if (end == arg[j] || *end != '\0' || errno != 0) break;  // next keyword
    if (type < 1 || type > ntypes) {
      const std::string msg = std::string("Fix ") + fix_style + ": reject_types: atom type '" + arg[j] +
                              "' is not in 1.." + std::to_string(ntypes);
      lmp->error->all(FLERR, msg.c_str());
    }
    reject[static_cast<std::size_t>(type)] = true;
  }
  if (j == iarg + 1) {
    const std::string msg = std::string("Fix ") + fix_style +
                            ": reject_types expects at least one atom type (integer), got " +
                            (j < narg ? std::string("'") + arg[j] + "'" : std::string("nothing"));
    lmp->error->all(FLERR, msg.c_str());
  }
  reject_ = reject;
  return j;
}

}  // namespace LAMMPS_NS
