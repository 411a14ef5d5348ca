// SPDX-License-Identifier: GPL-3.0-or-later
#include "fix_sorter_camera.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <tuple>

#include "comm.h"
#include "error.h"
#include "modify.h"
#include "update.h"

#include "sorter/exchange/exchange_directory.h"
#include "sorter/exchange/text_format.h"
#include "valve_actuator.h"

using namespace LAMMPS_NS;
using namespace FixConst;

namespace exchange = sorter::exchange;

namespace {

const char *const style_name = "sorter/camera";

// A frame is due in the current step when its time lies in [t_now, t_now + dt). Times that
// fall on a step boundary up to this fraction of dt belong to the later step, so that rounding
// in t_start + k/f never moves a frame by a whole step.
constexpr double step_tolerance = 1.0e-6;

[[noreturn]] void illegal(Error *error, const std::string &what) {
  error->all(FLERR, ("Illegal fix " + std::string(style_name) + " command: " + what).c_str());
  std::abort();  // error->all does not return
}

double number_argument(Error *error, const char *keyword, const char *text, const char *expected) {
  char *end = nullptr;
  errno = 0;
  const double value = std::strtod(text, &end);
  if (end == text || *end != '\0' || errno == ERANGE || !std::isfinite(value)) {
    illegal(error, "keyword '" + std::string(keyword) + "' expects " + expected + ", found '" + text + "'");
  }
  return value;
}

void require_values(Error *error, int iarg, int count, int narg, const char *keyword, const char *expected) {
  if (iarg + count >= narg) {
    illegal(error, "keyword '" + std::string(keyword) + "' expects " + expected);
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

  std::string root_error;
  if (comm->me == 0) {
    try {
      exchange::ExchangeDirectory(directory_).prepare_for_new_run();
      if (!truth_path_.empty()) {
        truth_ = std::fopen(truth_path_.c_str(), "w");
        if (!truth_) throw std::runtime_error("cannot open truth file " + truth_path_ + ": " + std::strerror(errno));
        std::fputs("frame,row,id,x,y,vx,vy\n", truth_);
      }
    } catch (const std::exception &e) {
      root_error = e.what();
    }
  }
  fail_all_if_root_failed(root_error);
}

/* ----------------------------------------------------------------------
   The exchange outlives single runs: frame numbers and the lock-step go on across `run`
   commands, and the end marker is written only when the fix goes away (unfix, clear, or the
   end of the input script), never after a single run.
------------------------------------------------------------------------- */

FixSorterCamera::~FixSorterCamera() {
  if (comm->me != 0) return;
  if (truth_) std::fclose(truth_);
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
  bool window_given = false;
  for (int iarg = 3; iarg < narg; ++iarg) {
    const char *keyword = arg[iarg];
    if (std::strcmp(keyword, "exchange") == 0) {
      require_values(error, iarg, 1, narg, keyword, "a directory");
      directory_ = arg[++iarg];
    } else if (std::strcmp(keyword, "mode") == 0) {
      require_values(error, iarg, 1, narg, keyword, "lockstep or record");
      const char *value = arg[++iarg];
      if (std::strcmp(value, "lockstep") == 0) {
        mode_ = Mode::lockstep;
      } else if (std::strcmp(value, "record") == 0) {
        mode_ = Mode::record;
      } else {
        illegal(error, "keyword 'mode' expects lockstep or record, found '" + std::string(value) + "'");
      }
    } else if (std::strcmp(keyword, "rate") == 0) {
      require_values(error, iarg, 1, narg, keyword, "a frame rate [Hz]");
      rate_ = number_argument(error, keyword, arg[++iarg], "a frame rate > 0 [Hz]");
      if (!(rate_ > 0.0)) illegal(error, "keyword 'rate' expects a frame rate > 0 [Hz], found " + std::string(arg[iarg]));
    } else if (std::strcmp(keyword, "window") == 0) {
      require_values(error, iarg, 4, narg, keyword, "x_lo x_hi y_lo y_hi [m]");
      x_lo_ = number_argument(error, keyword, arg[iarg + 1], "x_lo [m]");
      x_hi_ = number_argument(error, keyword, arg[iarg + 2], "x_hi [m]");
      y_lo_ = number_argument(error, keyword, arg[iarg + 3], "y_lo [m]");
      y_hi_ = number_argument(error, keyword, arg[iarg + 4], "y_hi [m]");
      iarg += 4;
      window_given = true;
    } else if (std::strcmp(keyword, "start") == 0) {
      require_values(error, iarg, 1, narg, keyword, "the time of frame 0 [s]");
      start_time_ = number_argument(error, keyword, arg[++iarg], "the time of frame 0 [s]");
      start_given_ = true;
    } else if (std::strcmp(keyword, "timeout") == 0) {
      require_values(error, iarg, 1, narg, keyword, "a time [s]");
      timeout_ = number_argument(error, keyword, arg[++iarg], "a time > 0 [s]");
      if (!(timeout_ > 0.0)) illegal(error, "keyword 'timeout' expects a time > 0 [s], found " + std::string(arg[iarg]));
    } else if (std::strcmp(keyword, "nozzles") == 0) {
      require_values(error, iarg, 1, narg, keyword, "the ID of a sorter/nozzlebar fix");
      nozzles_id_ = arg[++iarg];
    } else if (std::strcmp(keyword, "extents") == 0) {
      require_values(error, iarg, 1, narg, keyword, "yes or no");
      const char *value = arg[++iarg];
      if (std::strcmp(value, "yes") == 0) {
        extents_ = true;
      } else if (std::strcmp(value, "no") == 0) {
        extents_ = false;
      } else {
        illegal(error, "keyword 'extents' expects yes or no, found '" + std::string(value) + "'");
      }
    } else if (std::strcmp(keyword, "truth") == 0) {
      require_values(error, iarg, 1, narg, keyword, "a file name");
      truth_path_ = arg[++iarg];
    } else if (std::strcmp(keyword, "reject_types") == 0) {
      iarg = colours_.parse(lmp, style_name, narg, arg, iarg) - 1;
    } else {
      illegal(error, "unknown keyword '" + std::string(keyword) +
                         "' (expected exchange, mode, rate, window, start, timeout, nozzles, extents, truth or "
                         "reject_types)");
    }
  }

  if (directory_.empty()) illegal(error, "keyword 'exchange DIRECTORY' is required");
  if (window_given && !(x_lo_ < x_hi_ && y_lo_ < y_hi_)) {
    illegal(error, "keyword 'window' expects x_lo < x_hi and y_lo < y_hi");
  }
  if (mode_ == Mode::record && !nozzles_id_.empty()) {
    illegal(error, "keyword 'nozzles' needs mode lockstep: a recording gets no valve commands");
  }
}

/* ---------------------------------------------------------------------- */

int FixSorterCamera::setmask() { return END_OF_STEP | POST_RUN; }

/* ---------------------------------------------------------------------- */

void FixSorterCamera::init() {
  const double period = 1.0 / rate_;
  if (period < update->dt * (1.0 - step_tolerance)) {
    illegal(error, "frame period 1/rate = " + std::to_string(period) + " s is shorter than the time step " +
                       std::to_string(update->dt) + " s");
  }

  actuator_ = nullptr;
  if (!nozzles_id_.empty()) {
    const int ifix = modify->find_fix(nozzles_id_.c_str());
    if (ifix < 0) illegal(error, "keyword 'nozzles': no fix with ID '" + nozzles_id_ + "'");
    actuator_ = dynamic_cast<ValveActuator *>(modify->fix[ifix]);
    if (!actuator_) {
      illegal(error, "keyword 'nozzles': fix '" + nozzles_id_ + "' (" + modify->fix[ifix]->style +
                         ") cannot open valves; give the ID of a sorter/nozzlebar fix");
    }
  }
  bodies_.init();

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
  if (truth_) std::fflush(truth_);
  const std::string unapplied =
      commands_unapplied_ > 0 ? ", " + std::to_string(commands_unapplied_) + " not applied (no 'nozzles' fix)" : "";
  const std::string summary = "fix " + std::string(style_name) + " " + id + ": " + std::to_string(next_frame_) +
                              " frames in " + directory_ + " so far, " + std::to_string(commands_received_) +
                              " valve commands received" + unapplied + "\n";
  if (screen) std::fputs(summary.c_str(), screen);
  if (logfile) std::fputs(summary.c_str(), logfile);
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
    error->all(FLERR, ("Fix sorter/camera: simulation time went back from " + std::to_string(last_frame_time_) +
                       " s to " + std::to_string(now) + " s (reset_timestep?); frames must advance in time")
                          .c_str());
  }
  for (;;) {
    const double lookahead = frame_time(next_frame_) - now;
    if (lookahead >= dt * (1.0 - step_tolerance)) return;
    if (lookahead < -step_tolerance * dt) {
      error->all(FLERR, ("Fix sorter/camera: frame " + std::to_string(next_frame_) + " was due at t = " +
                         std::to_string(frame_time(next_frame_)) + " s, before the current time " +
                         std::to_string(now) + " s; set 'start' to a time not in the past")
                            .c_str());
    }
    take_frame(next_frame_, std::max(lookahead, 0.0));
    last_frame_time_ = frame_time(next_frame_);
    ++next_frame_;
  }
}

/* ---------------------------------------------------------------------- */

void FixSorterCamera::take_frame(long frame, double lookahead) {
  const std::vector<Sighting> rows = gather_on_root(sightings(lookahead));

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

  long counts[2] = {static_cast<long>(rows.size()), static_cast<long>(commands.size())};
  MPI_Bcast(counts, 2, MPI_LONG, 0, world);
  last_count_ = counts[0];
  commands.resize(static_cast<std::size_t>(counts[1]));
  if (counts[1] > 0) MPI_Bcast(commands.data(), static_cast<int>(counts[1]), MPI_DOUBLE, 0, world);
  apply_commands(commands);
}

/* ----------------------------------------------------------------------
   The bodies of the group that this rank owns and whose centre lies in the window at
   t_now + lookahead: every multi-sphere clump once (centre of mass, bounding box of its
   spheres) and every free sphere.
------------------------------------------------------------------------- */

std::vector<FixSorterCamera::Sighting> FixSorterCamera::sightings(double lookahead) {
  bodies_.update();
  std::vector<Sighting> found;
  for (const BodyState &body : bodies_.bodies()) {
    if (!(body.mask & groupbit)) continue;
    const double x = body.x[0] + body.v[0] * lookahead;
    const double y = body.x[1] + body.v[1] * lookahead;
    if (x < x_lo_ || x > x_hi_ || y < y_lo_ || y > y_hi_) continue;
    found.push_back({x, y, static_cast<double>(colours_.colour_class(body.type)), body.hi[0] - body.lo[0],
                     body.hi[1] - body.lo[1], static_cast<double>(body.tag), body.v[0], body.v[1]});
  }
  return found;
}

/* ----------------------------------------------------------------------
   Rows of all ranks on rank 0, sorted by x, then y (then id), so that a frame does not depend
   on how the bodies are spread over ranks: serial and parallel frames are byte-identical.
------------------------------------------------------------------------- */

std::vector<FixSorterCamera::Sighting> FixSorterCamera::gather_on_root(const std::vector<Sighting> &local) {
  const int nprocs = comm->nprocs;
  const int send_count = static_cast<int>(local.size()) * sighting_doubles;
  std::vector<int> counts(comm->me == 0 ? nprocs : 0);
  MPI_Gather(&send_count, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, world);

  std::vector<int> displacements(counts.size());
  int total = 0;
  for (std::size_t p = 0; p < counts.size(); ++p) {
    displacements[p] = total;
    total += counts[p];
  }
  std::vector<Sighting> all(static_cast<std::size_t>(total / sighting_doubles));
  static_assert(sizeof(Sighting) == sighting_doubles * sizeof(double), "Sighting must be a flat row of doubles");
  MPI_Gatherv(local.data(), send_count, MPI_DOUBLE, all.data(), counts.data(), displacements.data(), MPI_DOUBLE, 0,
              world);
  std::sort(all.begin(), all.end(), [](const Sighting &a, const Sighting &b) {
    return std::tie(a.x, a.y, a.tag) < std::tie(b.x, b.y, b.tag);
  });
  return all;
}

/* ---------------------------------------------------------------------- */

void FixSorterCamera::publish_on_root(long frame, const std::vector<Sighting> &rows) {
  exchange::Frame image;
  image.index = frame;
  image.time = frame_time(frame);
  image.has_extents = extents_;
  image.detections.reserve(rows.size());
  for (const Sighting &s : rows) {
    image.detections.push_back({s.x, s.y, static_cast<int>(s.color), s.extent_x, s.extent_y});
  }
  exchange_->write_frame(image);
  write_truth(frame, rows);
}

/* ---------------------------------------------------------------------- */

void FixSorterCamera::write_truth(long frame, const std::vector<Sighting> &rows) {
  if (!truth_) return;
  // Same decimals as the frame file, so a row's x and y match its frame line character by character.
  constexpr int position_decimals = 7;
  std::string text;
  for (std::size_t row = 0; row < rows.size(); ++row) {
    const Sighting &s = rows[row];
    text += std::to_string(frame) + ',' + std::to_string(row) + ',' + std::to_string(static_cast<long>(s.tag)) + ',' +
            exchange::format_fixed(s.x, position_decimals) + ',' + exchange::format_fixed(s.y, position_decimals) +
            ',' + exchange::format_fixed(s.vx, position_decimals) + ',' +
            exchange::format_fixed(s.vy, position_decimals) + '\n';
  }
  if (std::fputs(text.c_str(), truth_) < 0 || std::fflush(truth_) != 0) {
    throw std::runtime_error("cannot write truth file " + truth_path_ + ": " + std::strerror(errno));
  }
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
  MPI_Bcast(&length, 1, MPI_INT, 0, world);
  if (length == 0) return;
  std::string message = root_error;
  message.resize(static_cast<std::size_t>(length));
  MPI_Bcast(&message[0], length, MPI_CHAR, 0, world);
  error->all(FLERR, ("Fix sorter/camera " + std::string(id) + ": " + message).c_str());
}
