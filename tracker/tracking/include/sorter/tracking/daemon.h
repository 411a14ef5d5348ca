// SPDX-License-Identifier: GPL-3.0-or-later
// The two ways to run the tracker: `serve` (lock-step with the DEM) and `replay` (offline over
// recorded frames). Both feed the same Tracker frame by frame and write the same CSVs, so they
// give identical outputs on the same frames. Files and protocol: docs/protocol.md.
#pragma once

#include <fstream>
#include <iosfwd>
#include <stdexcept>
#include <string>

#include "sorter/tracking/options.h"
#include "sorter/tracking/tracker.h"

namespace sorter::tracking {

/// Writes the predictions and commands CSVs, flushed after every frame so that a run that
/// stops on bad input keeps everything decided so far.
class ResultWriter {
public:
  static constexpr const char* predictions_header =
      "track,color,t_exit,x_exit,y_exit,vx,vy,t_bar,y_bar,nozzle,last_frame,last_row";
  static constexpr const char* commands_header = "frame,nozzle,t_open,t_close";

  /// Empty paths are not written. Throws std::runtime_error if a file cannot be created.
  ResultWriter(const std::string& predictions_path, const std::string& commands_path);
  void write(const FrameResult& result);

private:
  std::ofstream predictions_, commands_;
  std::string predictions_path_, commands_path_;
};

struct RunSummary {
  long frames = 0;
  long last_frame = -1;
  long detections = 0;
  long predictions = 0;
  long commands = 0;
  long unpredictable_exits = 0;
  long merged_detections = 0;
  long live_tracks_at_end = 0;
  double measurement_sigma = 0.0;  ///< the filter's at the end [m] (the estimate's, by default)
};

/// A run stopped on an error; what() holds the cause and says which outputs were kept.
class RunError : public std::runtime_error {
public:
  RunError(const std::string& cause, const RunSummary& summary);
  const RunSummary& summary() const noexcept { return summary_; }

private:
  RunSummary summary_;
};

/// Answers the DEM frame by frame until it publishes `end`. Throws exchange::ExchangeError,
/// before any output is opened, for a directory of an earlier run
/// (ExchangeDirectory::check_fresh_for_serving), and RunError for anything that stops the run.
RunSummary run_serve(const DaemonOptions& options);
/// Tracks every frame_*.txt of options.directory in frame order. Throws RunError.
RunSummary run_replay(const DaemonOptions& options);

std::string describe(const RunSummary& summary);

}  // namespace sorter::tracking
