// SPDX-License-Identifier: GPL-3.0-or-later
#include "fix_sorter_camera.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdlib>
#include <exception>
#include <stdexcept>
#include <thread>

#include "comm.h"
#include "error.h"
#include "fix_args.h"
#include "gather_rows.h"
#include "modify.h"
#include "restart_state.h"
#include "update.h"

#include "sorter/exchange/exchange_directory.h"
#include "sorter/exchange/text_format.h"
#include "valve_actuator.h"

using namespace LAMMPS_NS;
using namespace FixConst;

namespace exchange = sorter::exchange;

namespace {

const char *const style_name = "sorter/camera";
constexpr std::int64_t kStateVersion = 1;

// A frame is due in the current step when its time lies in [t_now, t_now + dt). Times that
// fall on a step boundary up to this fraction of dt belong to the later step, so that rounding
// in t_start + k/f never moves a frame by a whole step.
constexpr double step_tolerance = 1.0e-6;

// MPI_Bcast from rank 0 that sleeps while it waits. Rank 0 may wait seconds for the tracker, and
// a blocking broadcast spins the other ranks on the cores the tracker needs (measured:
// docs/benchmarks.md, sorter/camera). The pause grows to 200 us, far below a frame period.
void broadcast_while_root_waits(void *data, int count, MPI_Datatype type, MPI_Comm world) {
  MPI_Request request;
  MPI_Ibcast(data, count, type, 0, world, &request);
  auto pause = std::chrono::microseconds(5);
  for (int done = 0;;) {
    MPI_Test(&request, &done, MPI_STATUS_IGNORE);
    if (done) return;
    std::this_thread::sleep_for(pause);
    pause = std::min(std::chrono::microseconds(200), pause * 2);
  }
}

}  // namespace

/* ---------------------------------------------------------------------- */

FixSorterCamera::FixSorterCamera(LAMMPS *instance, int narg, char **arg)
    : Fix(instance, narg, arg), bodies_(instance) {
  parse_arguments(narg, arg);

  nevery = 1;  // frames fall between arbitrary steps; the due test per step is a comparison
  vector_flag = 1;
  size_vector = 3;
  global_freq = 1;
  extvector = 0;

  if (!start_given_) start_time_ = update->get_cur_time();

  if (!truth_path_.empty()) truth_ = std::make_unique<RootCsvFile>(lmp, style_name, truth_path_, "frame,row,id,x,y,vx,vy");
  restart_global = 1;
  keep_records(this);
}

/* ----------------------------------------------------------------------
   The exchange outlives single runs: frame numbers and the lock-step go on across `run`
   commands, and the end marker is written only when the fix goes away (unfix, clear, or the
   end of the input script), never after a single run.
------------------------------------------------------------------------- */

FixSorterCamera::~FixSorterCamera() {
  forget_records(this);
  // At the end of the input LIGGGHTS 3.8 deletes comm (and update, neighbor, force) before the
  // fixes: a destructor asks MPI for the rank.
  int rank = 0;
  MPI_Comm_rank(world, &rank);
  if (rank != 0 || !prepared_) return;  // no run, no exchange to end
  try {
    exchange::ExchangeDirectory(directory_).write_end();
  } catch (const std::exception &e) {
    // A destructor cannot raise a LIGGGHTS error; the tracker will time out instead.
    if (screen) std::fprintf(screen, "WARNING: fix %s %s: could not write the end marker: %s\n", style_name, id, e.what());
    if (logfile) std::fprintf(logfile, "WARNING: fix %s %s: could not write the end marker: %s\n", style_name, id, e.what());
  }
}

/* ---------------------------------------------------------------------- */

void FixSorterCamera::parse_arguments(int narg, char **arg) {
  const FixArgs args(lmp, style_name, narg, arg);
  const auto positive = [&](int i, const char *what, const char *unit) {
    const double value = args.number(i, what);
    if (!(value > 0.0)) {
      args.fail((std::string(what) + " expects a value > 0 " + unit + ", got '" + args.word(i) + "'").c_str());
    }
    return value;
  };
  const auto choice = [&](int i, const char *what, const char *first, const char *second) {
    args.require(i, what, (std::string(first) + " or " + second).c_str());
    if (args.is(i, first)) return true;
    if (args.is(i, second)) return false;
    args.fail((std::string(what) + " expects " + first + " or " + second + ", got '" + args.word(i) + "'").c_str());
  };

  bool window_given = false;
  for (int i = 3; i < narg; ++i) {
    if (args.is(i, "exchange")) {
      args.require(++i, "keyword 'exchange'", "a directory");
      directory_ = args.word(i);
    } else if (args.is(i, "mode")) {
      mode_ = choice(++i, "keyword 'mode'", "lockstep", "record") ? Mode::lockstep : Mode::record;
    } else if (args.is(i, "rate")) {
      rate_ = positive(++i, "keyword 'rate'", "[Hz]");
    } else if (args.is(i, "window")) {
      x_lo_ = args.number(i + 1, "keyword 'window' (x_lo)");
      x_hi_ = args.number(i + 2, "keyword 'window' (x_hi)");
      y_lo_ = args.number(i + 3, "keyword 'window' (y_lo)");
      y_hi_ = args.number(i + 4, "keyword 'window' (y_hi)");
      i += 4;
      window_given = true;
    } else if (args.is(i, "start")) {
      start_time_ = args.number(++i, "keyword 'start'");
      start_given_ = true;
    } else if (args.is(i, "timeout")) {
      timeout_ = positive(++i, "keyword 'timeout'", "[s]");
    } else if (args.is(i, "nozzles")) {
      args.require(++i, "keyword 'nozzles'", "the ID of a sorter/nozzlebar fix");
      nozzles_id_ = args.word(i);
    } else if (args.is(i, "extents")) {
      extents_ = choice(++i, "keyword 'extents'", "yes", "no");
    } else if (args.is(i, "truth")) {
      args.require(++i, "keyword 'truth'", "a file name");
      truth_path_ = args.word(i);
    } else if (args.is(i, "noise")) {
      centroid_error_ = args.centroid_error(i + 1);
      i += 2;
    } else if (args.is(i, "reject_types")) {
      i = colours_.parse(lmp, style_name, narg, arg, i) - 1;
    } else {
      args.unknown_keyword(i);
    }
  }

  if (directory_.empty()) args.fail("keyword 'exchange DIRECTORY' is required");
  if (window_given && !(x_lo_ < x_hi_ && y_lo_ < y_hi_)) {
    args.fail("keyword 'window' expects x_lo < x_hi and y_lo < y_hi");
  }
  if (mode_ == Mode::record && !nozzles_id_.empty()) {
    args.fail("keyword 'nozzles' needs mode lockstep: a recording gets no valve commands");
  }
}

/* ---------------------------------------------------------------------- */

int FixSorterCamera::setmask() { return END_OF_STEP | POST_RUN; }

/* ---------------------------------------------------------------------- */

void FixSorterCamera::init() {
  const double period = 1.0 / rate_;
  if (period < update->dt * (1.0 - step_tolerance)) {
    fail("frame period 1/rate = " + std::to_string(period) + " s is shorter than the time step " +
         std::to_string(update->dt) + " s");
  }

  actuator_ = nullptr;
  if (!nozzles_id_.empty()) {
    const int ifix = modify->find_fix(nozzles_id_.c_str());
    if (ifix < 0) fail("keyword 'nozzles': no fix with ID '" + nozzles_id_ + "'");
    actuator_ = dynamic_cast<ValveActuator *>(modify->fix[ifix]);
    if (!actuator_) {
      fail("keyword 'nozzles': fix '" + nozzles_id_ + "' (" + modify->fix[ifix]->style +
           ") cannot open valves; give the ID of a sorter/nozzlebar fix");
    }
  }
  bodies_.init();
  if (truth_) truth_->begin();

  // At the first init, after restart() if the run continues a checkpoint: the directory must be
  // fresh, or be the recording that the checkpoint continues.
  std::string root_error;
  if (comm->me == 0 && !prepared_) {
    try {
      if (continued_) exchange::ExchangeDirectory(directory_).prepare_to_continue_recording(next_frame_);
      else exchange::ExchangeDirectory(directory_).prepare_for_new_run();
    } catch (const std::exception &e) {
      root_error = e.what();
    }
  }
  prepared_ = true;
  fail_all_if_root_failed(root_error);

  if (comm->me == 0) {
    exchange::ExchangeOptions options;
    options.timeout = std::chrono::duration<double>(timeout_);
    if (actuator_) options.valve_count = actuator_->valve_count();
    exchange_ = std::make_unique<exchange::ExchangeDirectory>(directory_, options);
  }
}

/* ---------------------------------------------------------------------- */

void FixSorterCamera::setup(int) { take_due_frames(); }

void FixSorterCamera::end_of_step() { take_due_frames(); }

/* ---------------------------------------------------------------------- */

void FixSorterCamera::post_run() {
  if (comm->me != 0) return;
  const std::string unapplied =
      commands_unapplied_ > 0 ? ", " + std::to_string(commands_unapplied_) + " not applied (no 'nozzles' fix)" : "";
  const std::string summary = "fix " + std::string(style_name) + " " + id + ": " + std::to_string(next_frame_) +
                              " frames so far (exchange directory " + directory_ + "), " +
                              std::to_string(commands_received_) + " valve commands received" + unapplied + "\n";
  if (screen) std::fputs(summary.c_str(), screen);
  if (logfile) std::fputs(summary.c_str(), logfile);
}

/* ----------------------------------------------------------------------
   A checkpoint: the frames so far are in the directory and the truth file (flushed every
   frame); the state keeps where the frames go on. A lock-step exchange is written too (a fork
   may be taken with the camera on) but cannot be continued: the tracker's state is in no
   checkpoint.
------------------------------------------------------------------------- */

void FixSorterCamera::write_restart(FILE *fp) {
  const std::int64_t truth_length = truth_ ? truth_->checkpoint_length() : -1;
  if (comm->me != 0) return;
  StateWriter state(style_name, kStateVersion);
  state.put(directory_);
  state.put(static_cast<std::int64_t>(mode_ == Mode::record ? 1 : 0));
  state.put(rate_);
  state.put(start_time_);
  state.put(static_cast<std::int64_t>(next_frame_));
  state.put(last_frame_time_);
  state.put(static_cast<std::int64_t>(last_count_));
  state.put(static_cast<std::int64_t>(commands_received_));
  state.put(static_cast<std::int64_t>(commands_unapplied_));
  state.put(truth_ ? truth_->path() : std::string());
  state.put(truth_length);
  state.write(fp);
}

void FixSorterCamera::restart(char *buffer) {
  std::string directory, truth_path;
  std::int64_t recording = 0, next_frame = 0, last_count = 0, received = 0, unapplied = 0, truth_length = 0;
  double rate = 0.0, start_time = 0.0, last_frame_time = 0.0;
  read_state(lmp, buffer, style_name, kStateVersion, [&](StateReader &state) {
    directory = state.text();
    recording = state.integer();
    rate = state.real();
    start_time = state.real();
    next_frame = state.integer();
    last_frame_time = state.real();
    last_count = state.integer();
    received = state.integer();
    unapplied = state.integer();
    truth_path = state.text();
    truth_length = state.integer();
    if (next_frame < 0) throw DamagedState{"its frame count is negative"};
  });
  if (!continues_record(lmp, style_name, id, directory, directory_)) return;
  if (!recording || mode_ != Mode::record)
    fail("the checkpoint continues the lock-step exchange in " + directory_ +
         ": a run with a tracker cannot be continued (its state is in no checkpoint); start it again, or record frames "
         "(mode record) and replay them");
  if (rate != rate_)
    fail("the checkpoint's recording runs at " + std::to_string(rate) + " Hz, this fix at " + std::to_string(rate_) +
         " Hz: a recording keeps its frame rate");
  if (truth_path != (truth_ ? truth_->path() : std::string()))
    fail("the checkpoint's recording has the truth file '" + truth_path + "'; give this fix the same keyword truth");
  if (truth_) truth_->continue_at(truth_length);
  continued_ = true;
  start_time_ = start_time;  // the frame times go on; the keyword start is the fresh run's
  next_frame_ = next_frame;
  last_frame_time_ = last_frame_time;
  last_count_ = last_count;
  commands_received_ = received;
  commands_unapplied_ = unapplied;
}

/* ---------------------------------------------------------------------- */

double FixSorterCamera::compute_vector(int n) {
  switch (n) {
    case 0: return static_cast<double>(next_frame_);
    case 1: return static_cast<double>(last_count_);
    default: return static_cast<double>(commands_received_);
  }
}

/* ---------------------------------------------------------------------- */

double FixSorterCamera::frame_time(long frame) const { return start_time_ + static_cast<double>(frame) / rate_; }

/* ----------------------------------------------------------------------
   Called at the end of every step (and in setup, for a frame at the run's first time).
   Frame k is taken in the last step that does not pass t_k, with the bodies moved on to t_k
   along their current velocity (error |a| dt^2 / 2), so the tracker's answer is in before the
   DEM advances past t_k, as the protocol demands.
------------------------------------------------------------------------- */

void FixSorterCamera::take_due_frames() {
  const double now = update->get_cur_time();
  const double dt = update->dt;
  if (next_frame_ > 0 && now < last_frame_time_ - dt) {
    fail("simulation time went back from " + std::to_string(last_frame_time_) + " s to " + std::to_string(now) +
         " s (reset_timestep?); frames must advance in time");
  }
  for (;;) {
    const double lookahead = frame_time(next_frame_) - now;
    if (lookahead >= dt * (1.0 - step_tolerance)) return;
    if (lookahead < -step_tolerance * dt) {
      fail("frame " + std::to_string(next_frame_) + " was due at t = " + std::to_string(frame_time(next_frame_)) +
           " s, before the current time " + std::to_string(now) + " s; set 'start' to a time not in the past");
    }
    take_frame(next_frame_, std::max(lookahead, 0.0));
    last_frame_time_ = frame_time(next_frame_);
    ++next_frame_;
  }
}

/* ---------------------------------------------------------------------- */

void FixSorterCamera::take_frame(long frame, double lookahead) {
  std::vector<double> rows = gather_rows(world, sightings(frame, lookahead));
  // Sorted by x, then y (then id): a frame does not depend on how the bodies are spread over
  // ranks, so serial and parallel frames are byte-identical.
  sort_rows(rows, columns, {column_x, column_y, column_id});

  std::string root_error;
  std::vector<double> commands;  // valve, open, close per command
  if (comm->me == 0) {
    try {
      publish_on_root(frame, rows);
      if (mode_ == Mode::lockstep) {
        for (const exchange::ValveCommand &c : exchange_->wait_nozzle_commands(frame).commands) {
          commands.insert(commands.end(), {static_cast<double>(c.valve), c.t_open, c.t_close});
        }
      }
    } catch (const std::exception &e) {
      root_error = e.what();
    }
  }
  fail_all_if_root_failed(root_error);

  long counts[2] = {static_cast<long>(rows.size() / columns), static_cast<long>(commands.size())};
  MPI_Bcast(counts, 2, MPI_LONG, 0, world);
  last_count_ = counts[0];
  commands.resize(static_cast<std::size_t>(counts[1]));
  if (counts[1] > 0) MPI_Bcast(commands.data(), static_cast<int>(counts[1]), MPI_DOUBLE, 0, world);
  apply_commands(commands);
}

/* ----------------------------------------------------------------------
   The bodies of the group that this rank owns and whose centre lies in the window at
   t_now + lookahead: every multi-sphere clump once (centre of mass, bounding box of its
   spheres) and every free sphere. Whether a body is seen depends on its true centre; the
   position it is seen at carries the centroid error (`noise`).
------------------------------------------------------------------------- */

std::vector<double> FixSorterCamera::sightings(long frame, double lookahead) {
  bodies_.update();
  const double time = frame_time(frame);
  std::vector<double> rows;
  for (const BodyState &body : bodies_.bodies()) {
    if (!(body.mask & groupbit)) continue;
    const double x = body.x[0] + body.v[0] * lookahead;
    const double y = body.x[1] + body.v[1] * lookahead;
    if (x < x_lo_ || x > x_hi_ || y < y_lo_ || y > y_hi_) continue;
    const std::array<double, 2> offset = centroid_error_.offset(time, body.tag);
    rows.insert(rows.end(), {x + offset[0], y + offset[1], static_cast<double>(colours_.colour_class(body.type)),
                             body.hi[0] - body.lo[0], body.hi[1] - body.lo[1], static_cast<double>(body.tag),
                             body.v[0], body.v[1]});
  }
  return rows;
}

/* ---------------------------------------------------------------------- */

void FixSorterCamera::publish_on_root(long frame, const std::vector<double> &rows) {
  exchange::Frame image;
  image.index = frame;
  image.time = frame_time(frame);
  image.has_extents = extents_;
  image.detections.reserve(rows.size() / columns);
  for (std::size_t r = 0; r < rows.size(); r += columns) {
    const double *row = &rows[r];
    image.detections.push_back(
        {row[column_x], row[column_y], static_cast<int>(row[column_colour]), row[column_extent_x], row[column_extent_y]});
  }
  exchange_->write_frame(image);
  write_truth(frame, rows);
}

/* ---------------------------------------------------------------------- */

void FixSorterCamera::write_truth(long frame, const std::vector<double> &rows) {
  if (!truth_) return;
  // Same decimals as the frame file, so a row's x and y match its frame line character by character.
  constexpr int position_decimals = 7;
  std::string text;
  for (std::size_t r = 0; r < rows.size(); r += columns) {
    const double *row = &rows[r];
    text += std::to_string(frame) + ',' + std::to_string(r / columns) + ',' +
            std::to_string(static_cast<long>(row[column_id])) + ',' +
            exchange::format_fixed(row[column_x], position_decimals) + ',' +
            exchange::format_fixed(row[column_y], position_decimals) + ',' +
            exchange::format_fixed(row[column_vx], position_decimals) + ',' +
            exchange::format_fixed(row[column_vy], position_decimals) + '\n';
  }
  truth_->print("%s", text.c_str());
  const std::string problem = truth_->flush_on_root();  // every frame, so a run that stops keeps it
  if (!problem.empty()) throw std::runtime_error(problem);
}

// Nothing is held back (the truth file is flushed every frame): only the marker is missing.
void FixSorterCamera::write_held_records(bool) {
  if (truth_) truth_->mark_ended_early(true);
}

/* ---------------------------------------------------------------------- */

void FixSorterCamera::apply_commands(const std::vector<double> &flat) {
  const long count = static_cast<long>(flat.size() / 3);
  commands_received_ += count;
  if (count == 0) return;
  if (!actuator_) {
    if (commands_unapplied_ == 0 && comm->me == 0) {
      error->warning(FLERR, "Fix sorter/camera: the tracker sent valve commands but no 'nozzles' fix is given; "
                            "they are counted, not applied");
    }
    commands_unapplied_ += count;
    return;
  }
  for (std::size_t c = 0; c + 2 < flat.size(); c += 3) {
    actuator_->schedule_opening(static_cast<int>(flat[c]), flat[c + 1], flat[c + 2]);
  }
}

/* ----------------------------------------------------------------------
   Rank 0 does all file work; when it fails, every rank stops with its message (error->all
   prints it once and shuts MPI down cleanly).
------------------------------------------------------------------------- */

void FixSorterCamera::fail_all_if_root_failed(const std::string &root_error) {
  int length = static_cast<int>(root_error.size());
  broadcast_while_root_waits(&length, 1, MPI_INT, world);
  if (length == 0) return;
  std::string message = root_error;
  message.resize(static_cast<std::size_t>(length));
  MPI_Bcast(&message[0], length, MPI_CHAR, 0, world);
  fail(message);
}

/* ---------------------------------------------------------------------- */

void FixSorterCamera::fail(const std::string &message) {
  const std::string text = "Fix " + std::string(style_name) + " " + id + ": " + message;
  error->all(FLERR, text.c_str());
  std::abort();  // Error::all does not return
}
