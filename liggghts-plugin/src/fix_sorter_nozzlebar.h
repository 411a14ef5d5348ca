// SPDX-License-Identifier: GPL-3.0-or-later
// fix sorter/nozzlebar: the valves of the nozzle bar. Places copies of one valve's jet field
// along the bar, keeps each valve's open intervals (ValveActuator) and pushes the bodies inside
// the field with the Di Felice / Hoelzer-Sommerfeld force of Pieper et al. (2018), eq. 9 to 12,
// integrated over each step along the slip's exact relaxation, so that stiff drag stays stable and
// accurate. Doc: doc/fix_sorter_nozzlebar.md.
#ifdef FIX_CLASS

FixStyle(sorter/nozzlebar,FixSorterNozzlebar)

#else

#ifndef LMP_FIX_SORTER_NOZZLEBAR_H
#define LMP_FIX_SORTER_NOZZLEBAR_H

#include "drag_law.h"
#include "fix.h"
#include "jet_field.h"
#include "valve_actuator.h"
#include "valve_schedule.h"

#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace LAMMPS_NS {

template <typename T>
class ScalarContainer;

class FixSorterNozzlebar : public Fix, public ValveActuator {
 public:
  FixSorterNozzlebar(class LAMMPS *, int, char **);
  ~FixSorterNozzlebar() override;

  int setmask() override;
  void init() override;
  void setup(int) override;
  void post_force(int) override;
  double compute_vector(int) override;
  void write_restart(FILE *) override;
  void restart(char *) override;
  int pack_reverse_comm(int, int, double *) override;
  void unpack_reverse_comm(int, int *, double *) override;

  // ValveActuator
  int valve_count() const override;
  int valve_at(double y) const override;
  void schedule_opening(int valve, double t_open, double t_close) override;
  std::optional<sorter::tracking::JetPlane> jet_plane() const override;

 private:
  void parse_shape(const class FixArgs &args, int i);
  struct DragShape {
    double diameter;  // volume-equivalent [m]; 0: the body's own volume
    sorter::drag::FrictionLaw law;
  };

  void apply_drag(double dt_kick);  // push_bodies, timed
  void push_bodies(double dt_kick);
  bool gather_candidates();
  int push_candidates(double dt_kick);
  void synchronise_openings();
  void load_field();
  const DragShape *shape_of(bool clump, int type, int clump_template) const;
  [[noreturn]] void fail(const std::string &message) const;      // collective (Error::all)
  [[noreturn]] void fail_one(const std::string &message) const;  // this rank only (Error::one)

  std::string field_path_;
  std::unique_ptr<sorter::jet::JetBar> bar_;
  sorter::jet::ValveSchedule schedule_;
  std::vector<sorter::jet::Opening> pending_;  // from schedule_opening(), merged at the next force
  std::vector<unsigned char> open_;            // per valve, at the current force evaluation
  double last_force_time_;                     // time of the latest force evaluation [s]

  sorter::drag::Fluid fluid_ = sorter::drag::air;
  double voidfraction_ = 1.0;
  std::map<int, sorter::drag::Shape> shapes_by_type_;  // as given; diameter 0: the body's own volume
  std::map<int, sorter::drag::Shape> shapes_by_template_;
  std::map<int, DragShape> shape_by_type_;
  std::map<int, DragShape> shape_by_template_;
  DragShape sphere_shape_;  // plain spheres without a shape keyword
  class FixMultisphere *multisphere_ = nullptr;

  // Per force evaluation, reused: atoms near the bar, the clumps they belong to (local body
  // indices) with their spheres, the plain spheres, and one body's spheres and force shares.
  std::vector<int> candidates_, picked_, plain_, slot_of_body_, sphere_start_, sphere_list_, fill_;
  std::vector<std::pair<int, int>> pairs_;
  std::vector<sorter::jet::Sphere> spheres_;
  std::vector<sorter::jet::Vec3> offsets_, shares_, centred_;
  std::vector<double> radii_;
  bool gathered_ = false;  // the lists above hold until LIGGGHTS re-neighbours
  ScalarContainer<int> *templates_ = nullptr;         // fix multisphere's per-body template index
  std::map<int, std::pair<double, double>> volume_diameter_;  // template -> (volume, diameter)

  std::vector<double> ghost_force_;  // per local+ghost atom, 3 components, for reverse comm

  // Per force evaluation, this rank: bodies in the field, force sum [N], largest dt/tau.
  long bodies_in_field_ = 0;
  double force_sum_[3] = {0.0, 0.0, 0.0};
  double stiffness_ = 0.0;
  int valves_open_ = 0;
  long split_body_steps_ = 0;  // force evaluations that sent sphere shares to another rank
  double seconds_ = 0.0;       // wall-clock time spent in this fix's force evaluations
};

}  // namespace LAMMPS_NS

#endif
#endif
