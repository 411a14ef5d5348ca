// SPDX-License-Identifier: GPL-3.0-or-later
#include "fix_sorter_departures.h"

#include "departure_record.h"
#include "fix_args.h"
#include "gather_rows.h"
#include "hand_over.h"
#include "restart_state.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "fix_multisphere.h"
#include "modify.h"
#include "multisphere.h"
#include "update.h"

#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace LAMMPS_NS {

using namespace FixConst;

namespace {

constexpr const char *kStyle = "sorter/departures";
constexpr const char *kContactsHeader = "id,other_id,step,t";
constexpr int kContactRowWidth = 4;
constexpr std::int64_t kStateVersion = 1;
}  // namespace

FixSorterDepartures::FixSorterDepartures(LAMMPS *lammps, int narg, char **arg)
    : Fix(lammps, narg, arg), bodies_(lammps) {
  FixArgs args(lmp, kStyle, narg, arg);
  std::string filename, contacts_name;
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
    } else if (args.is(iarg, "hold_max") || args.is(iarg, "settle")) {
      const double time = args.number(iarg + 1, arg[iarg]);
      if (!(time >= 0.0) || !std::isfinite(time))
        args.fail((std::string(arg[iarg]) + " expects a time >= 0, got '" + arg[iarg + 1] + "'").c_str());
      (args.is(iarg, "hold_max") ? hold_max_ : settle_) = time;
      iarg += 2;
    } else if (args.is(iarg, "contacts")) {
      contacts_name = args.text(iarg + 1, "contacts", "a file name");
      iarg += 2;
    } else if (args.is(iarg, "reject_types")) {
      iarg = colours_.parse(lmp, kStyle, narg, arg, iarg);
    } else {
      args.unknown_keyword(iarg);
    }
  }
  if (filename.empty()) args.fail("expects the keyword 'file FILE'");
  scalar_flag = 1;
  vector_flag = 1;
  size_vector = 5;
  global_freq = 1;
  extscalar = 1;
  extvector = 1;
  file_ = std::make_unique<RootCsvFile>(lmp, kStyle, filename, kDepartureHeader);
  if (!contacts_name.empty()) contacts_file_ = std::make_unique<RootCsvFile>(lmp, kStyle, contacts_name, kContactsHeader);
  restart_global = 1;
  keep_records(this);
}

FixSorterDepartures::~FixSorterDepartures() {
  forget_records(this);
  settle_all();
  flush();
  int rank = 0;
  MPI_Comm_rank(world, &rank);
  if (rank != 0) return;
  char summary[320];
  std::snprintf(summary, sizeof summary,
                "fix sorter/departures %s: %.0f bodies departed; %ld waited for a contact to end (longest %ld steps), "
                "%ld departures retracted, %zu bodies touched after departing by one that had not\n",
                id, departed_, held_bodies_, longest_hold_, retracted_, late_bodies_.size());
  if (screen) std::fputs(summary, screen);
  if (logfile) std::fputs(summary, logfile);
}

int FixSorterDepartures::setmask() { return POST_INTEGRATE | END_OF_STEP; }

void FixSorterDepartures::init() {
  multisphere_ = dynamic_cast<FixMultisphere *>(modify->find_fix_style("multisphere", 0));
  if (!multisphere_)
    error->all(FLERR, "Fix sorter/departures: records multi-sphere bodies; this scene has no fix multisphere");
  bodies_.init();
  file_->begin();
  if (contacts_file_) contacts_file_->begin();
  hold_max_steps_ = static_cast<long>(std::ceil(hold_max_ / update->dt - 1e-9));
  settle_steps_ = static_cast<long>(std::ceil(settle_ / update->dt - 1e-9));
}

// Right after the position update of the step: x at t, v and angmom at t - dt/2, the quaternion
// at t, of every body that is due (its centre past the plane, not departed). Whether it departs
// in this step is decided at its end, when the ghost spheres are at t too (hand_over_step).
void FixSorterDepartures::post_integrate() {
  Multisphere &ms = multisphere_->data();
  ScalarContainer<int> *clump_types = ms.prop().getElementProperty<ScalarContainer<int>>("clumptype");
  due_rows_.clear();
  for (int ib = 0; ib < ms.n_body(); ++ib) {
    Departure d{};
    ms.xcm(d.x, ib);
    d.id = ms.tag(ib);
    if (!(d.x[0] >= plane_x_) || departed_tags_.count(d.id)) continue;
    ms.vcm(d.v, ib);
    d.step = update->ntimestep;
    d.t = update->get_cur_time();
    d.clump_type = clump_types ? (*clump_types)(ib) : 0;
    d.type = ms.atomtype(ib);
    d.color = colours_.colour_class(d.type);
    d.mass = ms.mass(ib);
    ms.omega(d.omega, ib);
    ms.angmom(d.angmom, ib);
    ms.quat(d.quat, ib);
    due_rows_.resize(due_rows_.size() + kDepartureRowWidth);
    departure_to_row(d, &due_rows_[due_rows_.size() - kDepartureRowWidth]);
  }
}

void FixSorterDepartures::end_of_step() {
  hand_over_step();
  if (update->ntimestep % flush_every_ == 0) flush();
}

// Collective. Gathers every body that a due or provisionally departed body can touch (their boxes
// reach each other across the plane) to every rank, which all take the same decision
// (hand_over.h). Most steps nothing is near the plane, and two reductions settle that.
void FixSorterDepartures::hand_over_step() {
  bodies_.update(true);
  const auto departed = [&](long tag) { return departed_tags_.count(tag) != 0; };
  const auto provisional = [&](long tag) { return provisional_.count(tag) != 0; };
  double front = -1e300;  // the foremost sphere of the bodies not departed or departed provisionally
  for (const BodyState &b : bodies_.bodies())
    if (b.clump && (!departed(b.tag) || provisional(b.tag))) front = std::max(front, b.hi[0]);
  MPI_Allreduce(MPI_IN_PLACE, &front, 1, MPI_DOUBLE, MPI_MAX, world);
  double rear = 1e300;  // the hindmost sphere of the due, the provisional, and the departed within reach
  for (const BodyState &b : bodies_.bodies())
    if (b.clump && (departed(b.tag) ? b.lo[0] <= front : b.x[0] >= plane_x_)) rear = std::min(rear, b.lo[0]);
  MPI_Allreduce(MPI_IN_PLACE, &rear, 1, MPI_DOUBLE, MPI_MIN, world);
  if (rear > front) return;  // no body due or provisional, none departed within reach of one that is not

  // The due bodies are those whose state post_integrate took (a body inserted past the plane later
  // in the step is due in the next); their owners may have changed since.
  const std::vector<double> due_states = gather_rows_everywhere(world, due_rows_);
  std::unordered_set<long> due;
  for (std::size_t r = 0; r < due_states.size(); r += kDepartureRowWidth) due.insert(static_cast<long>(due_states[r]));

  const long step = update->ntimestep;
  const double *radius = atom->radius;
  std::vector<double> mine;
  for (int i = 0; i < bodies_.size(); ++i) {
    const BodyState &b = bodies_[i];
    const bool reach = departed(b.tag) ? provisional(b.tag) || b.lo[0] <= front : b.hi[0] >= rear;
    if (!b.clump || !reach) continue;
    const auto held = held_since_.find(b.tag);
    const bool must_go = hold_max_steps_ == 0 || (held != held_since_.end() && step - held->second >= hold_max_steps_);
    HandOverBody body{b.tag, departed(b.tag), due.count(b.tag) != 0, must_go, provisional(b.tag), {}};
    for (const int *s = bodies_.spheres_begin(i); s != bodies_.spheres_end(i); ++s) {
      const double *x = atom->x[*s];
      body.spheres.push_back(HandOverSphere{{x[0], x[1], x[2]}, radius ? radius[*s] : 0.0});
    }
    append_hand_over_body(body, mine);
  }
  const std::vector<HandOverBody> near = read_hand_over_bodies(gather_rows_everywhere(world, mine));
  const HandOverResult result = hand_over(near);

  const std::unordered_set<long> going(result.depart.begin(), result.depart.end());
  if (comm->me == 0)
    for (std::size_t r = 0; r < due_states.size(); r += kDepartureRowWidth) {
      const long tag = static_cast<long>(due_states[r]);
      if (going.count(tag))
        provisional_rows_[tag].assign(due_states.begin() + static_cast<long>(r),
                                      due_states.begin() + static_cast<long>(r + kDepartureRowWidth));
    }
  for (const HandOverBody &body : near) {
    if (!going.count(body.tag)) continue;
    departed_tags_.insert(body.tag);
    provisional_[body.tag] = step;
    if (body.must_go) forced_.insert(body.tag);  // its contact is reported, not undone
    const auto held = held_since_.find(body.tag);
    if (held == held_since_.end()) continue;
    ++held_bodies_;
    longest_hold_ = std::max(longest_hold_, step - held->second);
    held_since_.erase(held);
  }
  for (long tag : result.held) held_since_.emplace(tag, step);
  for (const auto &[a, b] : result.flight_contacts)
    for (long tag : {a, b})
      if (provisional(tag)) touched_in_flight_.insert(tag);

  for (const auto &pair : result.late_contacts) {
    const long tag = pair.first;
    if (provisional(tag) && !going.count(tag) && !forced_.count(tag) && !touched_in_flight_.count(tag)) {
      retract(tag);  // it departs again, with the body that caught it or once they part
      continue;
    }
    if (!late_pairs_.insert(pair).second) continue;
    late_bodies_.insert(tag);
    contact_rows_.insert(contact_rows_.end(), {static_cast<double>(tag), static_cast<double>(pair.second),
                                               static_cast<double>(step), update->get_cur_time()});
    if (comm->me == 0)
      error->warning(FLERR, ("Fix sorter/departures: body " + std::to_string(tag) + " is touched by body " +
                             std::to_string(pair.second) + ", which has not departed, at step " +
                             std::to_string(step) + ": a flight stage cannot reproduce that contact")
                                .c_str());
  }
  for (auto it = provisional_.begin(); it != provisional_.end();)
    it = step - it->second >= settle_steps_ ? settle(it) : std::next(it);
}

void FixSorterDepartures::retract(long tag) {
  departed_tags_.erase(tag);
  provisional_.erase(tag);
  forced_.erase(tag);
  provisional_rows_.erase(tag);
  ++retracted_;
}

std::map<long, long>::iterator FixSorterDepartures::settle(std::map<long, long>::iterator provisional) {
  const long tag = provisional->first;
  const auto row = provisional_rows_.find(tag);
  if (row != provisional_rows_.end()) {  // rank 0
    rows_.insert(rows_.end(), row->second.begin(), row->second.end());
    provisional_rows_.erase(row);
  }
  forced_.erase(tag);
  touched_in_flight_.erase(tag);
  return provisional_.erase(provisional);
}

void FixSorterDepartures::settle_all() {
  for (auto it = provisional_.begin(); it != provisional_.end();) it = settle(it);
}

void FixSorterDepartures::post_run() { flush(); }

// A checkpoint: the settled departures are in the files, whose lengths the state keeps, with what
// the hand-over decides from (the same on every rank) and rank 0's provisional departures, which
// may still be retracted after the checkpoint.
void FixSorterDepartures::write_restart(FILE *fp) {
  flush();
  const std::int64_t length = file_->checkpoint_length();
  const std::int64_t contacts_length = contacts_file_ ? contacts_file_->checkpoint_length() : -1;
  if (comm->me != 0) return;
  StateWriter state(kStyle, kStateVersion);
  state.put(file_->path());
  state.put(length);
  state.put(contacts_file_ ? contacts_file_->path() : std::string());
  state.put(contacts_length);
  state.put(departed_);
  state.put(static_cast<std::int64_t>(held_bodies_));
  state.put(static_cast<std::int64_t>(longest_hold_));
  state.put(static_cast<std::int64_t>(retracted_));
  state.put_integers(written_);
  state.put_integers(departed_tags_);
  state.put_pairs(held_since_);
  state.put_pairs(provisional_);
  state.put_integers(forced_);
  state.put_integers(touched_in_flight_);
  state.put_pairs(late_pairs_);
  state.put_integers(late_bodies_);
  std::vector<double> provisional_rows;
  for (const auto &entry : provisional_rows_)
    provisional_rows.insert(provisional_rows.end(), entry.second.begin(), entry.second.end());
  state.put(provisional_rows);
  state.write(fp);
}

void FixSorterDepartures::restart(char *buffer) {
  std::string path, contacts_path;
  std::int64_t length = 0, contacts_length = 0, held = 0, longest = 0, retracted = 0;
  double departed = 0.0;
  std::set<long> written, forced, touched, late_bodies;
  std::unordered_set<long> departed_tags;
  std::map<long, long> held_since, provisional;
  std::set<std::pair<long, long>> late_pairs;
  std::vector<double> provisional_rows;
  read_state(lmp, buffer, kStyle, kStateVersion, [&](StateReader &state) {
    path = state.text();
    length = state.integer();
    contacts_path = state.text();
    contacts_length = state.integer();
    departed = state.real();
    held = state.integer();
    longest = state.integer();
    retracted = state.integer();
    written = state.integers<std::set<long>>();
    departed_tags = state.integers<std::unordered_set<long>>();
    held_since = state.pairs<std::map<long, long>>();
    provisional = state.pairs<std::map<long, long>>();
    forced = state.integers<std::set<long>>();
    touched = state.integers<std::set<long>>();
    late_pairs = state.pairs<std::set<std::pair<long, long>>>();
    late_bodies = state.integers<std::set<long>>();
    provisional_rows = state.reals();
    if (provisional_rows.size() % kDepartureRowWidth != 0)
      throw DamagedState{"its provisional departures are not rows of " + std::to_string(kDepartureRowWidth)};
  });
  if (!continues_record(lmp, kStyle, id, path, file_->path())) return;
  if (contacts_path != (contacts_file_ ? contacts_file_->path() : std::string()))
    error->all(FLERR, ("Fix sorter/departures: the checkpoint continues " + path + " with the contacts file '" +
                       contacts_path + "'; give this fix the same keyword contacts")
                          .c_str());
  file_->continue_at(length);
  if (contacts_file_) contacts_file_->continue_at(contacts_length);
  held_bodies_ = held;
  longest_hold_ = longest;
  retracted_ = retracted;
  departed_tags_ = std::move(departed_tags);
  held_since_ = std::move(held_since);
  provisional_ = std::move(provisional);
  forced_ = std::move(forced);
  touched_in_flight_ = std::move(touched);
  late_pairs_ = std::move(late_pairs);
  late_bodies_ = std::move(late_bodies);
  if (comm->me != 0) return;
  departed_ = departed;
  written_ = std::move(written);
  for (std::size_t r = 0; r < provisional_rows.size(); r += kDepartureRowWidth) {
    const long tag = static_cast<long>(provisional_rows[r]);
    provisional_rows_[tag].assign(provisional_rows.begin() + static_cast<long>(r),
                                  provisional_rows.begin() + static_cast<long>(r + kDepartureRowWidth));
  }
}

// Provisional departures are settled as they stand: the run ends before anything could undo them.
void FixSorterDepartures::write_held_records(bool all_ranks) {
  settle_all();
  if (all_ranks) flush();
  file_->mark_ended_early(all_ranks);
  if (contacts_file_) contacts_file_->mark_ended_early(all_ranks);
}

// Rank 0 holds every row (hand_over_step gathers them there).
void FixSorterDepartures::flush() {
  sort_rows(rows_, kDepartureRowWidth, {1, 0});  // step, id
  for (std::size_t r = 0; r < rows_.size(); r += kDepartureRowWidth) {
    const Departure d = departure_from_row(&rows_[r]);
    if (!written_.insert(d.id).second) continue;
    file_->print("%s", departure_line(d).c_str());
    departed_ += 1.0;
  }
  rows_.clear();
  file_->flush();
  if (!contacts_file_) return;
  for (std::size_t r = 0; r < contact_rows_.size(); r += kContactRowWidth)
    contacts_file_->print("%.0f,%.0f,%.0f,%.17g\n", contact_rows_[r], contact_rows_[r + 1], contact_rows_[r + 2],
                          contact_rows_[r + 3]);
  contact_rows_.clear();
  contacts_file_->flush();
}

// Bodies departed so far (written at the last flush).
double FixSorterDepartures::compute_scalar() {
  double total = departed_;
  MPI_Bcast(&total, 1, MPI_DOUBLE, 0, world);
  return total;
}

// f_ID[1] bodies departed, [2] of them held back by a contact first, [3] bodies touched after
// departing by one that had not (reported), [4] the longest hold [steps], [5] departures retracted.
double FixSorterDepartures::compute_vector(int n) {
  switch (n) {
    case 0: return compute_scalar();
    case 1: return static_cast<double>(held_bodies_);
    case 2: return static_cast<double>(late_bodies_.size());
    case 3: return static_cast<double>(longest_hold_);
    default: return static_cast<double>(retracted_);
  }
}

}  // namespace LAMMPS_NS
