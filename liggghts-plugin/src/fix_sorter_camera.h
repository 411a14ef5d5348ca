// SPDX-License-Identifier: GPL-3.0-or-later
// fix sorter/camera: the area camera over the belt end. Every 1/f s it publishes a frame of
// the bodies inside its window through the coupling protocol (docs/protocol.md), waits for
// the tracker's nozzle commands and hands them to the nozzle bar. Doc: doc/fix_sorter_camera.md.
#ifdef FIX_CLASS

FixStyle(sorter/camera,FixSorterCamera)

#else

#ifndef LMP_FIX_SORTER_CAMERA_H
#define LMP_FIX_SORTER_CAMERA_H

#include "body_access.h"
#include "centroid_error.h"
#include "fix.h"
#include "record_keepers.h"
#include "root_csv_file.h"

#include <memory>
#include <string>
#include <vector>

namespace sorter::exchange {
class ExchangeDirectory;
}  // namespace sorter::exchange

namespace LAMMPS_NS {

class ValveActuator;

class FixSorterCamera : public Fix, private RecordKeeper {
 public:
  FixSorterCamera(class LAMMPS *, int, char **);
  ~FixSorterCamera() override;

  int setmask() override;
  void init() override;
  void setup(int) override;
  void end_of_step() override;
  void post_run() override;
  void write_restart(FILE *) override;
  void restart(char *) override;
  double compute_vector(int) override;

 private:
  // One body in the window: a row of doubles, gathered from all ranks to rank 0.
  enum Column {
    column_x, column_y, column_colour, column_extent_x, column_extent_y, column_id, column_vx, column_vy, columns
  };

  enum class Mode { lockstep, record };

  void parse_arguments(int narg, char **arg);
  double frame_time(long frame) const;
  void take_due_frames();
  void take_frame(long frame, double lookahead);
  std::vector<double> sightings(long frame, double lookahead);
  void publish_on_root(long frame, const std::vector<double> &rows);
  void apply_commands(const std::vector<double> &flat);
  void write_truth(long frame, const std::vector<double> &rows);
  void write_held_records(bool all_ranks) override;
  void fail_all_if_root_failed(const std::string &root_error);
  [[noreturn]] void fail(const std::string &message);

  // keywords
  std::string directory_;
  Mode mode_ = Mode::lockstep;
  double rate_ = 200.0;  // Hz
  double x_lo_ = -0.10, x_hi_ = 0.0, y_lo_ = -0.09, y_hi_ = 0.09;
  bool start_given_ = false;
  double start_time_ = 0.0;
  double timeout_ = 60.0;  // s
  std::string nozzles_id_;
  bool extents_ = false;
  std::string truth_path_;
  sorter::camera::CentroidError centroid_error_{0.0, 1};
  ColourClasses colours_;

  // state
  BodyAccess bodies_;
  ValveActuator *actuator_ = nullptr;
  std::unique_ptr<sorter::exchange::ExchangeDirectory> exchange_;  // rank 0 only
  std::unique_ptr<RootCsvFile> truth_;                              // keyword truth
  bool prepared_ = false;     // the exchange directory checked (or, continued, cut back) at the first init
  bool continued_ = false;    // the fix continues a recording from a checkpoint
  long next_frame_ = 0;
  double last_frame_time_ = 0.0;
  long last_count_ = 0;
  long commands_received_ = 0;
  long commands_unapplied_ = 0;
};

}  // namespace LAMMPS_NS

#endif
#endif
