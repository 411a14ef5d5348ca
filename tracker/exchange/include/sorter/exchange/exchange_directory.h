// SPDX-License-Identifier: GPL-3.0-or-later
// The coupling protocol of docs/protocol.md: one directory, files published under the lock rule,
// the DEM and the tracker advancing in lock-step, frame by frame.
#pragma once

#include <chrono>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <boost/filesystem/path.hpp>

#include "sorter/exchange/frame_file.h"
#include "sorter/exchange/nozzle_file.h"

namespace sorter::exchange {

/// An exchange file could not be created, written or read.
class ExchangeError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// The other side did not publish the awaited file in time.
class ExchangeTimeout : public ExchangeError {
public:
  /// `cause`, when known, says why ("its lock ... has been held for 75.0 s"); `hint` what to check.
  ExchangeTimeout(const boost::filesystem::path& awaited, double seconds, const std::string& hint,
                  const std::string& cause = {});
  const std::string& awaited() const noexcept { return awaited_; }

private:
  std::string awaited_;
};

struct ExchangeOptions {
  std::chrono::duration<double> timeout{60.0};  ///< how long to wait for the other side
  std::chrono::microseconds poll_interval{200};  ///< first polling period; grows to 5 ms while idle
  int valve_count = default_valve_count;        ///< for validating nozzle commands
};

class ExchangeDirectory {
public:
  static constexpr const char* end_marker = "end";

  explicit ExchangeDirectory(boost::filesystem::path directory, ExchangeOptions options = {});

  const boost::filesystem::path& path() const noexcept { return directory_; }
  const ExchangeOptions& options() const noexcept { return options_; }

  // --- the lock rule -------------------------------------------------------------------
  /// Creates NAME.lock exclusively, writes and closes NAME, removes NAME.lock.
  /// Refuses to rewrite an existing NAME.
  void publish(const std::string& name, std::string_view content) const;
  /// NAME exists and, checked after that, NAME.lock does not.
  bool is_published(const std::string& name) const;
  /// Waits until NAME is published and returns its content; throws ExchangeTimeout.
  /// `hint` completes the timeout message ("is the tracker running?"), which also says how long
  /// NAME.lock has been held if it still exists.
  std::string wait_and_read(const std::string& name, const std::string& hint) const;

  // --- the DEM's side ------------------------------------------------------------------
  /// Creates the directory if needed, checks it is writable and refuses one that already
  /// holds exchange files of an earlier run.
  void prepare_for_new_run() const;
  /// For a recording continued from a checkpoint at which frames 0 .. next_frame - 1 were
  /// written: removes what the run wrote after it (frames from next_frame on, their locks, the
  /// end marker). Refuses a directory without frame next_frame - 1, or with nozzle commands (a
  /// lock-step exchange: the tracker's state is in no checkpoint).
  void prepare_to_continue_recording(long next_frame) const;
  void write_frame(const Frame& frame) const;
  NozzleCommands wait_nozzle_commands(long frame) const;
  void write_end() const;

  // --- the tracker's side --------------------------------------------------------------
  /// Refuses, naming the file, a directory that holds files of an earlier run: any name that
  /// starts with frame_ or nozzles_, the end marker, or any *.lock, except the first frame
  /// (frame_00000000.txt and its lock) of a DEM that started before the tracker. A directory
  /// that does not exist yet is fresh.
  void check_fresh_for_serving() const;
  /// The next frame, or nothing once the DEM has published the end marker. A timeout says how
  /// long the frame's (or the end marker's) lock has been held if one exists.
  std::optional<Frame> wait_frame_or_end(long frame) const;
  void write_nozzle_commands(const NozzleCommands& commands) const;

  // --- recorded runs (offline replay) ----------------------------------------------------
  /// The numbers of all frame_<digits>.txt files, ascending. A frame whose lock still exists
  /// is an error: the recording is not finished.
  std::vector<long> published_frames() const;
  /// Reads and checks a published frame (its header number must match its name).
  Frame read_frame(long frame) const;

private:
  boost::filesystem::path file(const std::string& name) const { return directory_ / name; }
  std::string read_file(const std::string& name) const;
  /// "its lock D/NAME.lock has been held for 75.0 s ..." if that lock exists, else empty.
  std::string held_lock(const std::string& name) const;

  boost::filesystem::path directory_;
  ExchangeOptions options_;
};

}  // namespace sorter::exchange
