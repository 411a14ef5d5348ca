// SPDX-License-Identifier: GPL-3.0-or-later
#include "fix_sorter_nozzlebar.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix_args.h"
#include "fix_multisphere.h"
#include "modify.h"
#include "multisphere.h"
#include "neighbor.h"
#include "restart_state.h"
#include "update.h"

#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <tuple>

using namespace LAMMPS_NS;
using sorter::drag::Shape;
using sorter::jet::Vec3;

namespace {

constexpr double pi = 3.14159265358979323846;
constexpr const char *kStyle = "Fix sorter/nozzlebar";
constexpr const char *kStateName = "sorter/nozzlebar";
constexpr std::int64_t kStateVersion = 1;
constexpr int kVectorSize = 10;

// Splits a body force F over its spheres (offsets r_i from the centre of mass) so that the shares
// add up to F and their torque about the centre of mass is zero: the averaged jet force of the
// paper acts through the centre of mass. Volume shares v_i F alone would leave the torque
// T0 = (sum v_i r_i) x F, since the spheres overlap and the centre of mass (Monte-Carlo) is not
// their volume centroid; the smallest internal couple g_i = lambda x q_i (q_i = r_i - mean r,
// sum g_i = 0) with J lambda = -T0, J = sum(|q|^2 I - q q^T), cancels it. Only a torque about the
// axis of a straight rod cannot be cancelled (J is singular there); it is regularised away.
void torque_free_shares(const std::vector<Vec3> &r, const std::vector<double> &radius, const double force[3],
                        std::vector<Vec3> &shares, std::vector<Vec3> &q) {
  const std::size_t n = r.size();
  shares.assign(n, Vec3{force[0], force[1], force[2]});
  if (n == 1) return;
  double volume = 0.0;
  for (double ri : radius) volume += ri * ri * ri;
  Vec3 mean{0.0, 0.0, 0.0}, lever{0.0, 0.0, 0.0};
  for (std::size_t i = 0; i < n; ++i) {
    const double v = radius[i] * radius[i] * radius[i] / volume;
    for (int d = 0; d < 3; ++d) {
      shares[i][d] = v * force[d];
      lever[d] += v * r[i][d];
      mean[d] += r[i][d] / static_cast<double>(n);
    }
  }
  const Vec3 t0{lever[1] * force[2] - lever[2] * force[1], lever[2] * force[0] - lever[0] * force[2],
                lever[0] * force[1] - lever[1] * force[0]};
  double j[3][3] = {{0.0}};
  q.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (int d = 0; d < 3; ++d) q[i][d] = r[i][d] - mean[d];
    const double qq = q[i][0] * q[i][0] + q[i][1] * q[i][1] + q[i][2] * q[i][2];
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) j[a][b] += (a == b ? qq : 0.0) - q[i][a] * q[i][b];
  }
  const double trace = j[0][0] + j[1][1] + j[2][2];
  if (!(trace > 0.0)) return;  // all spheres at one point
  for (int a = 0; a < 3; ++a) j[a][a] += 1e-9 * trace;
  // Solve J lambda = -T0 by Cramer's rule (J symmetric positive definite after regularisation).
  const auto det3 = [](const double m[3][3]) {
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
           m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  };
  const double det = det3(j);
  Vec3 lambda{};
  for (int col = 0; col < 3; ++col) {
    double m[3][3];
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) m[a][b] = b == col ? -t0[a] : j[a][b];
    lambda[col] = det3(m) / det;
  }
  for (std::size_t i = 0; i < n; ++i) {
    shares[i][0] += lambda[1] * q[i][2] - lambda[2] * q[i][1];
    shares[i][1] += lambda[2] * q[i][0] - lambda[0] * q[i][2];
    shares[i][2] += lambda[0] * q[i][1] - lambda[1] * q[i][0];
  }
}

}  // namespace

FixSorterNozzlebar::FixSorterNozzlebar(LAMMPS *instance, int narg, char **arg)
    : Fix(instance, narg, arg),
      schedule_(1),
      last_force_time_(-HUGE_VAL),
      sphere_shape_{0.0, sorter::drag::FrictionLaw(1.0, 1.0, sorter::drag::air, 1.0)} {
  sorter::jet::BarPlacement placement;
  placement.axis = {0.0, 1.0, 0.0};
  bool have_origin = false, have_direction = false, have_pitch = false, have_valves = false;
  std::vector<sorter::jet::Opening> static_openings;
  std::vector<std::string> schedule_files;

  const FixArgs args(lmp, "sorter/nozzlebar", narg, arg);
  const auto vector3 = [&](int i, const char *what) {
    Vec3 v{args.number(i, what), args.number(i + 1, what), args.number(i + 2, what)};
    const double norm = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (!(norm > 0.0)) args.fail((std::string(what) + " expects a non-zero vector").c_str());
    for (double &c : v) c /= norm;
    return v;
  };

  int i = 3;
  while (i < narg) {
    if (args.is(i, "field")) {
      field_path_ = args.text(i + 1, "field", "a jet field file");
      i += 2;
    } else if (args.is(i, "origin")) {
      for (int d = 0; d < 3; ++d) placement.origin[d] = args.number(i + 1 + d, "origin");
      have_origin = true;
      i += 4;
    } else if (args.is(i, "direction")) {
      placement.direction = vector3(i + 1, "direction");
      have_direction = true;
      i += 4;
    } else if (args.is(i, "axis")) {
      placement.axis = vector3(i + 1, "axis");
      i += 4;
    } else if (args.is(i, "pitch")) {
      placement.pitch = args.number(i + 1, "pitch");
      if (!(placement.pitch > 0.0)) args.fail("pitch expects a positive distance");
      have_pitch = true;
      i += 2;
    } else if (args.is(i, "valves")) {
      const long valves = args.integer(i + 1, "valves");
      if (valves < 1 || valves > 100000) args.fail("valves expects a number of valves from 1 to 100000");
      placement.valves = static_cast<int>(valves);
      have_valves = true;
      i += 2;
    } else if (args.is(i, "overlap")) {
      const std::string mode = args.text(i + 1, "overlap", "'sum' or 'largest'");
      if (mode == "sum") placement.overlap = sorter::jet::Overlap::sum;
      else if (mode == "largest") placement.overlap = sorter::jet::Overlap::largest;
      else args.fail(("overlap expects 'sum' or 'largest', got '" + mode + "'").c_str());
      i += 2;
    } else if (args.is(i, "fluid")) {
      fluid_.density = args.number(i + 1, "fluid");
      fluid_.viscosity = args.number(i + 2, "fluid");
      if (!(fluid_.density > 0.0) || !(fluid_.viscosity > 0.0))
        args.fail("fluid expects a positive density and a positive viscosity");
      i += 3;
    } else if (args.is(i, "voidfraction")) {
      voidfraction_ = args.number(i + 1, "voidfraction");
      if (!(voidfraction_ > 0.0 && voidfraction_ <= 1.0)) args.fail("voidfraction expects a value in (0, 1]");
      i += 2;
    } else if (args.is(i, "shape")) {
      parse_shape(args, i);
      i += 6;
    } else if (args.is(i, "open")) {
      const long valve = args.integer(i + 1, "open");
      if (valve < 0 || valve > 100000) args.fail(("open: valve " + std::to_string(valve) + " does not exist").c_str());
      static_openings.push_back({static_cast<int>(valve), args.number(i + 2, "open"), args.number(i + 3, "open")});
      i += 4;
    } else if (args.is(i, "schedule")) {
      schedule_files.push_back(args.text(i + 1, "schedule", "a file of openings 'valve t_open t_close'"));
      i += 2;
    } else {
      args.unknown_keyword(i);
    }
  }
  if (field_path_.empty()) fail("keyword 'field FILE' is required");
  if (!have_origin) fail("keyword 'origin x y z' is required (the start of the bar)");
  if (!have_direction) fail("keyword 'direction sx sy sz' is required (the jet axis)");
  if (!have_pitch || !have_valves) fail("keywords 'pitch p' and 'valves N' are required (the scene's valves)");

  try {
    bar_ = std::make_unique<sorter::jet::JetBar>(sorter::jet::JetField::read_geometry(field_path_), placement);
  } catch (const std::exception &e) {
    fail(e.what());
  }
  schedule_ = sorter::jet::ValveSchedule(placement.valves);
  for (const auto &file : schedule_files) {
    try {
      const auto openings = sorter::jet::read_schedule(file, placement.valves);
      static_openings.insert(static_openings.end(), openings.begin(), openings.end());
    } catch (const std::exception &e) {
      fail(std::string("schedule: ") + e.what());
    }
  }
  for (const auto &o : static_openings) {
    try {
      schedule_.add(o, -HUGE_VAL);
    } catch (const std::exception &e) {
      fail("open " + std::to_string(o.valve) + ": " + e.what());
    }
  }
  open_.assign(static_cast<std::size_t>(placement.valves), 0);

  // The drag constants of every shape, now that the fluid is known.
  const auto law = [&](const Shape &shape) {
    return DragShape{shape.diameter, sorter::drag::FrictionLaw(shape.sphericity, shape.crosswise_sphericity, fluid_,
                                                               voidfraction_)};
  };
  for (const auto &[type, shape] : shapes_by_type_) shape_by_type_.emplace(type, law(shape));
  for (const auto &[id_, shape] : shapes_by_template_) shape_by_template_.emplace(id_, law(shape));
  sphere_shape_ = law({0.0, 1.0, 1.0});

  vector_flag = 1;
  size_vector = kVectorSize;
  global_freq = 1;
  extvector = 0;
  comm_reverse = 3;
  restart_global = 1;
}

FixSorterNozzlebar::~FixSorterNozzlebar() = default;

// A checkpoint: the valves' schedule (every opening still to come or under way, those decided in
// the last step included). The jet field is read again when a valve next opens.
void FixSorterNozzlebar::write_restart(FILE *fp) {
  synchronise_openings();
  if (comm->me != 0) return;
  StateWriter state(kStateName, kStateVersion);
  state.put(static_cast<std::int64_t>(schedule_.valves()));
  state.put(static_cast<std::int64_t>(schedule_.scheduled()));
  state.put(static_cast<std::int64_t>(schedule_.late()));
  std::vector<double> openings;
  for (const auto &o : schedule_.openings()) openings.insert(openings.end(), {static_cast<double>(o.valve), o.open, o.close});
  state.put(openings);
  state.write(fp);
}

// The restart file's schedule replaces the one of the keywords: a checkpoint's includes them.
void FixSorterNozzlebar::restart(char *buffer) {
  std::int64_t valves = 0, scheduled = 0, late = 0;
  std::vector<double> flat;
  read_state(lmp, buffer, kStateName, kStateVersion, [&](StateReader &state) {
    valves = state.integer();
    scheduled = state.integer();
    late = state.integer();
    flat = state.reals();
    if (flat.size() % 3 != 0) throw DamagedState{"its openings are not triples (valve, open, close)"};
  });
  if (valves != schedule_.valves())
    fail("the restart file's schedule is for " + std::to_string(valves) + " valves, this bar has " +
         std::to_string(schedule_.valves()));
  std::vector<sorter::jet::Opening> openings;
  for (std::size_t k = 0; k < flat.size(); k += 3) openings.push_back({static_cast<int>(flat[k]), flat[k + 1], flat[k + 2]});
  try {
    schedule_ = sorter::jet::ValveSchedule::restored(schedule_.valves(), openings, scheduled, late);
  } catch (const std::exception &e) {
    fail(std::string("the restart file's schedule is damaged: ") + e.what());
  }
}

void FixSorterNozzlebar::fail(const std::string &message) const {
  error->all(FLERR, (std::string(kStyle) + ": " + message).c_str());
  std::abort();  // not reached: Error::all ends the run
}

void FixSorterNozzlebar::fail_one(const std::string &message) const {
  error->one(FLERR, (std::string(kStyle) + " " + id + ": " + message).c_str());
  std::abort();  // not reached: Error::one aborts
}

// shape type T d phi phi_perp | shape template K d phi phi_perp; d = 'volume' takes the body's own.
void FixSorterNozzlebar::parse_shape(const FixArgs &args, int i) {
  const std::string kind = args.text(i + 1, "shape", "'type T d phi phi_perp' or 'template K d phi phi_perp'");
  if (kind != "type" && kind != "template")
    args.fail(("shape expects 'type' or 'template' first, got '" + kind + "'").c_str());
  const std::string what = "shape " + kind;
  const long number = args.integer(i + 2, what.c_str());
  if (number < 1 || (kind == "type" && number > atom->ntypes))
    args.fail((what + " " + std::to_string(number) + ": expected " +
               (kind == "type" ? "an atom type 1.." + std::to_string(atom->ntypes) : std::string("a template >= 1")))
                  .c_str());
  const std::string where = what + " " + std::to_string(number);
  const bool own_volume = args.is(i + 3, "volume");
  Shape shape{};
  shape.diameter = own_volume ? 1.0 : args.number(i + 3, (where + ": the diameter").c_str());  // 1: a placeholder
  shape.sphericity = args.number(i + 4, (where + ": the sphericity").c_str());
  shape.crosswise_sphericity = args.number(i + 5, (where + ": the crosswise sphericity").c_str());
  const std::string problem = sorter::drag::validate(shape);
  if (!problem.empty()) args.fail((where + ": " + problem).c_str());
  if (own_volume) shape.diameter = 0.0;
  (kind == "type" ? shapes_by_type_ : shapes_by_template_)[static_cast<int>(number)] = shape;
}

int FixSorterNozzlebar::setmask() { return FixConst::POST_FORCE; }

void FixSorterNozzlebar::init() {
  // Prefix match: also multisphere/nointegration and the other variants.
  multisphere_ = dynamic_cast<FixMultisphere *>(modify->find_fix_style("multisphere", 0));
  if (FixMultisphere *ms = multisphere_) {
    // The fix-order trap: a per-sphere force fix after fix multisphere misses its setup sum,
    // i.e. the first half-kick of every run.
    int mine = -1, theirs = -1;
    for (int i = 0; i < modify->nfix; ++i) {
      if (modify->fix[i] == this) mine = i;
      if (modify->fix[i] == ms) theirs = i;
    }
    if (theirs < mine)
      fail("define it before fix multisphere (" + std::string(ms->id) +
           "): otherwise its forces miss the first half step of every run");
  }
  if (!shape_by_template_.empty() && !multisphere_)
    fail("'shape template' needs fix multisphere (plain spheres have no template)");
}

void FixSorterNozzlebar::setup(int) {
  gathered_ = false;  // atoms and bodies may have been added or removed between runs
  // The setup force drives only the first half-kick of the run.
  apply_drag(0.5 * update->dt);
}

void FixSorterNozzlebar::post_force(int) {
  // In velocity Verlet this force drives the second half-kick of this step and the first of the
  // next: it acts over one whole dt on the half-step velocity it was computed from.
  apply_drag(update->dt);
}

int FixSorterNozzlebar::valve_count() const { return bar_->valves(); }

int FixSorterNozzlebar::valve_at(double y) const {
  const auto &p = bar_->placement();
  if (std::abs(p.axis[1]) < 1e-12) fail_one("valve_at(y) needs a bar with a component along y");
  const double along = (y - p.origin[1]) / p.axis[1];
  const double index = std::floor(along / p.pitch);
  return static_cast<int>(std::min<double>(std::max(index, 0.0), p.valves - 1));
}

std::optional<sorter::tracking::JetPlane> FixSorterNozzlebar::jet_plane() const {
  const auto &p = bar_->placement();
  const bool along_y = std::abs(p.axis[0]) < 1e-12 && std::abs(p.axis[2]) < 1e-12;
  if (!along_y || std::abs(p.direction[1]) > 1e-12 || !(p.direction[2] > 0.0)) return std::nullopt;
  return sorter::tracking::JetPlane{p.origin[0], p.origin[2], p.direction[0], p.direction[2]};
}

void FixSorterNozzlebar::schedule_opening(int valve, double t_open, double t_close) {
  if (valve < 0 || valve >= bar_->valves())
    fail_one("valve " + std::to_string(valve) + " does not exist (valves 0 to " + std::to_string(bar_->valves() - 1) + ")");
  if (!std::isfinite(t_open) || !std::isfinite(t_close) || !(t_open <= t_close))
    fail_one("valve " + std::to_string(valve) + ": an opening needs finite times with t_open <= t_close");
  // The protocol allows a zero-length command (close not before open, docs/protocol.md): it opens nothing.
  if (t_open == t_close) return;
  pending_.push_back({valve, t_open, t_close});
}

// Openings may arrive on one rank (a predictor at the owner of a body) or on all (commands
// broadcast by the camera): gather them, drop copies, and give every rank the same schedule.
void FixSorterNozzlebar::synchronise_openings() {
  std::vector<sorter::jet::Opening> all;
  if (comm->nprocs > 1) {
    int mine = static_cast<int>(pending_.size());
    std::vector<int> counts(static_cast<std::size_t>(comm->nprocs));
    MPI_Allgather(&mine, 1, MPI_INT, counts.data(), 1, MPI_INT, world);
    int total = 0;
    std::vector<int> displs(counts.size());
    for (std::size_t r = 0; r < counts.size(); ++r) {
      displs[r] = 3 * total;
      total += counts[r];
      counts[r] *= 3;
    }
    if (total == 0) return;
    std::vector<double> send;
    for (const auto &o : pending_) send.insert(send.end(), {static_cast<double>(o.valve), o.open, o.close});
    std::vector<double> recv(static_cast<std::size_t>(3 * total));
    MPI_Allgatherv(send.data(), 3 * mine, MPI_DOUBLE, recv.data(), counts.data(), displs.data(), MPI_DOUBLE, world);
    for (int k = 0; k < total; ++k)
      all.push_back({static_cast<int>(recv[3 * k]), recv[3 * k + 1], recv[3 * k + 2]});
  } else {
    if (pending_.empty()) return;
    all.swap(pending_);
  }
  // The same opening from several ranks (or twice from one decider) is one opening.
  std::sort(all.begin(), all.end(), [](const auto &a, const auto &b) {
    return std::tie(a.valve, a.open, a.close) < std::tie(b.valve, b.open, b.close);
  });
  all.erase(std::unique(all.begin(), all.end(),
                        [](const auto &a, const auto &b) { return a.valve == b.valve && a.open == b.open && a.close == b.close; }),
            all.end());
  pending_.clear();
  // An opening is late if a force evaluation inside it has already passed.
  const double now = last_force_time_ + 0.5 * update->dt;
  for (const auto &o : all) schedule_.add(o, now);
}

void FixSorterNozzlebar::load_field() {
  try {
    bar_->set_field(sorter::jet::JetField::read(field_path_));
  } catch (const std::exception &e) {
    fail(e.what());
  }
  if (comm->me == 0) {
    const auto &g = bar_->placement();
    char line[512];
    std::snprintf(line, sizeof line, "%s %s: loaded jet field %s for %d valves at t = %.9g s\n", kStyle, id,
                  field_path_.c_str(), g.valves, update->get_cur_time());
    if (screen) std::fputs(line, screen);
    if (logfile) std::fputs(line, logfile);
  }
}

const FixSorterNozzlebar::DragShape *FixSorterNozzlebar::shape_of(bool clump, int type, int clump_template) const {
  if (clump) {
    const auto t = shape_by_template_.find(clump_template);
    if (t != shape_by_template_.end()) return &t->second;
  }
  const auto s = shape_by_type_.find(type);
  return s == shape_by_type_.end() ? nullptr : &s->second;
}

void FixSorterNozzlebar::apply_drag(double dt_kick) {
  const double started = MPI_Wtime();
  push_bodies(dt_kick);
  seconds_ += MPI_Wtime() - started;
}

void FixSorterNozzlebar::push_bodies(double dt_kick) {
  const double dt = update->dt;
  const double now = update->get_cur_time();
  synchronise_openings();
  last_force_time_ = now;
  // A valve blows at the force evaluation of step n if t_open <= t_n < t_close (to 1e-6 dt).
  valves_open_ = schedule_.open_at(now + 1e-6 * dt, open_);
  if (valves_open_ > 0 && !bar_->has_field()) load_field();
  bodies_in_field_ = 0;
  force_sum_[0] = force_sum_[1] = force_sum_[2] = 0.0;
  stiffness_ = 0.0;

  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  const bool parallel = comm->nprocs > 1;
  if (parallel) ghost_force_.assign(3 * static_cast<std::size_t>(nall), 0.0);
  const int ghost_forces = gather_candidates() ? push_candidates(dt_kick) : 0;
  if (parallel) {
    // Spheres of a body owned here may be owned by a neighbour: send their shares home.
    int any = 0;
    MPI_Allreduce(&ghost_forces, &any, 1, MPI_INT, MPI_MAX, world);
    if (any) {
      comm->reverse_comm_fix(this);
      ++split_body_steps_;
    }
  }
}

// The cheap test first: which spheres (owned or ghost) could belong to a body that reaches into
// the bar's bounds? Every sphere of such a body lies within 3 bounding radii of the bounds.
// Groups them by body: plain spheres (owned) are their own bodies, clump spheres go to the local
// body that owns them (each sphere once: owned or first ghost). Returns false if none.
// Atom and body indices change only when LIGGGHTS re-neighbours, and until then no atom moves
// more than half the skin: the list, gathered with the skin added, holds until the next build.
bool FixSorterNozzlebar::gather_candidates() {
  if (gathered_ && neighbor->ago != 0) return !picked_.empty() || !plain_.empty();
  gathered_ = true;
  Multisphere *ms = multisphere_ ? &multisphere_->data() : nullptr;
  templates_ = ms ? ms->prop().getElementProperty<ScalarContainer<int>>("clumptype") : nullptr;
  double reach = 0.0;
  if (ms)
    for (int ib = 0; ib < ms->n_body(); ++ib) reach = std::max(reach, 3.0 * ms->r_bound(ib));
  const auto &bounds = bar_->bounds();
  const int nall = atom->nlocal + atom->nghost;
  double **x = atom->x;
  const double *radius = atom->radius;
  candidates_.clear();
  double max_radius = 0.0;
  if (radius)
    for (int i = 0; i < nall; ++i) max_radius = std::max(max_radius, radius[i]);
  const double m = std::max(reach, max_radius) + neighbor->skin;
  const double lo[3] = {bounds[0][0] - m, bounds[0][1] - m, bounds[0][2] - m};
  const double hi[3] = {bounds[1][0] + m, bounds[1][1] + m, bounds[1][2] + m};
  const double *xs = x[0];  // atom positions are one contiguous block
  for (int i = 0; i < nall; ++i) {
    const double *p = xs + 3 * i;
    if (p[0] >= lo[0] && p[0] <= hi[0] && p[1] >= lo[1] && p[1] <= hi[1] && p[2] >= lo[2] && p[2] <= hi[2])
      candidates_.push_back(i);
  }
  picked_.clear();
  plain_.clear();
  if (candidates_.empty()) return false;

  if (ms && static_cast<int>(slot_of_body_.size()) < ms->n_body()) slot_of_body_.resize(ms->n_body(), -1);
  pairs_.clear();  // (slot, atom)
  for (const int i : candidates_) {
    const int tag = multisphere_ ? multisphere_->belongs_to(i) : -1;
    if (tag < 0) {
      if (i < atom->nlocal) plain_.push_back(i);
      continue;
    }
    const int ib = ms->map(tag);
    if (ib < 0 || !domain->is_owned_or_first_ghost(i)) continue;
    if (slot_of_body_[ib] < 0) {
      slot_of_body_[ib] = static_cast<int>(picked_.size());
      picked_.push_back(ib);
    }
    pairs_.push_back({slot_of_body_[ib], i});
  }
  // Spheres by body (counting sort), and the slots reset for the next call.
  sphere_start_.assign(picked_.size() + 1, 0);
  for (const auto &p : pairs_) ++sphere_start_[static_cast<std::size_t>(p.first) + 1];
  for (std::size_t k = 0; k < picked_.size(); ++k) sphere_start_[k + 1] += sphere_start_[k];
  sphere_list_.resize(pairs_.size());
  fill_.assign(sphere_start_.begin(), sphere_start_.end() - 1);
  for (const auto &p : pairs_) sphere_list_[static_cast<std::size_t>(fill_[static_cast<std::size_t>(p.first)]++)] = p.second;
  for (const int ib : picked_) slot_of_body_[ib] = -1;
  return !picked_.empty() || !plain_.empty();
}

// Pushes the gathered bodies that lie in the field; returns 1 if a share went to a ghost sphere.
int FixSorterNozzlebar::push_candidates(double dt_kick) {
  Multisphere *ms = multisphere_ ? &multisphere_->data() : nullptr;
  const auto &bounds = bar_->bounds();
  const int nlocal = atom->nlocal;
  double **x = atom->x;
  double **v = atom->v;
  double **f = atom->f;
  const double *radius = atom->radius;
  const int *mask = atom->mask;
  const bool periodic = domain->xperiodic || domain->yperiodic || domain->zperiodic;
  int ghost_forces = 0;

  const auto push = [&](const int *first, const int *last, const double *xcm, const double *vcm, double mass,
                        int type, int clump_template, double clump_volume) {
    Vec3 lo{HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi{-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
    int common_mask = ~0;
    for (const int *s = first; s != last; ++s) {
      const int i = *s;
      const double r = radius ? radius[i] : 0.0;
      common_mask &= mask[i];
      for (int d = 0; d < 3; ++d) {
        lo[d] = std::min(lo[d], x[i][d] - r);
        hi[d] = std::max(hi[d], x[i][d] + r);
      }
    }
    if (!(common_mask & groupbit)) return;
    for (int d = 0; d < 3; ++d)
      if (hi[d] < bounds[0][d] || lo[d] > bounds[1][d]) return;
    offsets_.clear();
    radii_.clear();
    for (const int *s = first; s != last; ++s) {
      const int i = *s;
      double delta[3] = {x[i][0] - xcm[0], x[i][1] - xcm[1], x[i][2] - xcm[2]};
      if (periodic) domain->minimum_image(delta);
      offsets_.push_back({delta[0], delta[1], delta[2]});
      radii_.push_back(radius ? radius[i] : 0.0);
    }
    sorter::jet::BodySample sample;
    if (valves_open_ == 0 && bar_->inside({xcm[0], xcm[1], xcm[2]})) {
      sample.in_field = true;  // all valves closed: still air, no cubes to visit
    } else {
      spheres_.clear();
      for (const int *s = first; s != last; ++s) spheres_.push_back({{x[*s][0], x[*s][1], x[*s][2]}, radius ? radius[*s] : 0.0});
      sample = bar_->sample_body(spheres_, {xcm[0], xcm[1], xcm[2]}, open_);
    }
    if (!sample.in_field) return;

    const DragShape *shape = shape_of(clump_template >= 0, type, clump_template);
    if (!shape) {
      if (clump_template >= 0)
        fail_one("a clump of atom type " + std::to_string(type) + " (template " + std::to_string(clump_template) +
                 ") entered the jet field without a shape: add 'shape type " + std::to_string(type) +
                 " d phi phi_perp' or 'shape template " + std::to_string(clump_template) + " d phi phi_perp'");
      shape = &sphere_shape_;  // a plain sphere is its own volume-equivalent sphere
    }
    double diameter = shape->diameter;
    if (!(diameter > 0.0)) {
      if (clump_template < 0) {
        diameter = 2.0 * radii_[0];
      } else {
        // All bodies of a template share its (Monte-Carlo) volume.
        auto &known = volume_diameter_[clump_template];
        if (!(known.first == clump_volume)) known = {clump_volume, std::cbrt(6.0 * clump_volume / pi)};
        diameter = known.second;
      }
    }
    const double slip[3] = {sample.velocity[0] - vcm[0], sample.velocity[1] - vcm[1], sample.velocity[2] - vcm[2]};
    const double speed = std::sqrt(slip[0] * slip[0] + slip[1] * slip[1] + slip[2] * slip[2]);
    // The air velocity is frozen over the kick: the exact relaxation of the slip (doc: Stability).
    const auto friction = sorter::drag::step_friction([&](double s) { return shape->law(s, diameter); }, speed, mass,
                                                      dt_kick);
    const double gain = friction.mean * sorter::drag::exponential_update_factor(friction.mean, mass, dt_kick);
    const double drag[3] = {gain * slip[0], gain * slip[1], gain * slip[2]};
    ++bodies_in_field_;
    stiffness_ = std::max(stiffness_, friction.initial * update->dt / mass);
    for (int d = 0; d < 3; ++d) force_sum_[d] += drag[d];

    torque_free_shares(offsets_, radii_, drag, shares_, centred_);
    std::size_t k = 0;
    for (const int *s = first; s != last; ++s, ++k) {
      const int i = *s;
      double *target = i < nlocal ? f[i] : &ghost_force_[3 * static_cast<std::size_t>(i)];
      if (i >= nlocal) ghost_forces = 1;
      for (int d = 0; d < 3; ++d) target[d] += shares_[k][d];
    }
  };

  for (const int i : plain_) {
    const double mass = atom->rmass ? atom->rmass[i] : atom->mass[atom->type[i]];
    push(&i, &i + 1, x[i], v[i], mass, atom->type[i], -1, 0.0);
  }
  for (std::size_t slot = 0; slot < picked_.size(); ++slot) {
    const int ib = picked_[slot];
    double xcm[3], vcm[3];
    ms->xcm(xcm, ib);
    ms->vcm(vcm, ib);
    const int clump_template = templates_ ? (*templates_)(ib) : 0;
    push(sphere_list_.data() + sphere_start_[slot], sphere_list_.data() + sphere_start_[slot + 1], xcm, vcm,
         ms->mass(ib), ms->atomtype(ib), clump_template, ms->volume(ib));
  }
  return ghost_forces;
}

int FixSorterNozzlebar::pack_reverse_comm(int n, int first, double *buf) {
  int m = 0;
  for (int i = first; i < first + n; ++i)
    for (int d = 0; d < 3; ++d) buf[m++] = ghost_force_[3 * static_cast<std::size_t>(i) + d];
  return 3;  // Comm::reverse_comm_fix wants the datums per atom
}

void FixSorterNozzlebar::unpack_reverse_comm(int n, int *list, double *buf) {
  double **f = atom->f;
  int m = 0;
  for (int k = 0; k < n; ++k)
    for (int d = 0; d < 3; ++d) f[list[k]][d] += buf[m++];
}

double FixSorterNozzlebar::compute_vector(int n) {
  double local = 0.0;
  MPI_Op op = MPI_SUM;
  switch (n) {
    case 0: local = static_cast<double>(bodies_in_field_); break;
    case 1: return valves_open_;
    case 2: return static_cast<double>(schedule_.scheduled());
    case 3: return static_cast<double>(schedule_.late());
    case 4: case 5: case 6: local = force_sum_[n - 4]; break;
    case 7: local = stiffness_; op = MPI_MAX; break;
    case 8: return static_cast<double>(split_body_steps_);
    case 9: local = seconds_; op = MPI_MAX; break;
    default: return 0.0;
  }
  double global = 0.0;
  MPI_Allreduce(&local, &global, 1, MPI_DOUBLE, op, world);
  return global;
}
