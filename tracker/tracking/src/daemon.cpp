// SPDX-License-Identifier: GPL-3.0-or-later
#include "sorter/tracking/daemon.h"

#include <fstream>
#include <utility>
#include <vector>

#include "sorter/exchange/exchange_directory.h"
#include "sorter/exchange/text_format.h"

namespace sorter::tracking {

using exchange::format_fixed;

namespace {

constexpr int time_decimals = 9;      // 1 ns
constexpr int position_decimals = 7;  // 0.1 µm, as in the frame files
constexpr int speed_decimals = 6;     // 1 µm/s

void open_csv(std::ofstream& stream, const std::string& path, const char* header) {
  if (path.empty()) return;
  stream.open(path, std::ios::out | std::ios::trunc);
  if (!stream) throw std::runtime_error("cannot create " + path);
  stream << header << '\n';
  stream.flush();
}

// Runs the tracker on one frame; a frame it refuses is the frame file's error, at the line of
// the time ("time T", line 2) or of the detection (after the three header lines).
const FrameResult& track_frame(Tracker& tracker, const exchange::Frame& frame, const std::string& source) {
  try {
    return tracker.process(frame);
  } catch (const RefusedFrame& refused) {
    const std::size_t line = refused.row() == RefusedFrame::time_row ? 2 : 4 + static_cast<std::size_t>(refused.row());
    throw exchange::FormatError(source, line, refused.what());
  }
}

std::string prediction_row(const Prediction& p) {
  return std::to_string(p.track) + ',' + std::to_string(p.color) + ',' + format_fixed(p.t_exit, time_decimals) + ',' +
         format_fixed(p.x_exit, position_decimals) + ',' + format_fixed(p.y_exit, position_decimals) + ',' +
         format_fixed(p.vx, speed_decimals) + ',' + format_fixed(p.vy, speed_decimals) + ',' +
         format_fixed(p.t_bar, time_decimals) + ',' + format_fixed(p.y_bar, position_decimals) + ',' +
         std::to_string(p.nozzle) + ',' + std::to_string(p.last_frame) + ',' + std::to_string(p.last_row) + '\n';
}

std::string command_row(long frame, const exchange::ValveCommand& c) {
  return std::to_string(frame) + ',' + std::to_string(c.valve) + ',' + format_fixed(c.t_open, time_decimals) + ',' +
         format_fixed(c.t_close, time_decimals) + '\n';
}

void account(RunSummary& summary, const exchange::Frame& frame, const FrameResult& result) {
  ++summary.frames;
  summary.last_frame = frame.index;
  summary.detections += static_cast<long>(frame.detections.size());
  summary.predictions += static_cast<long>(result.predictions.size());
  summary.commands += static_cast<long>(result.commands.size());
  summary.unpredictable_exits += result.unpredictable_exits;
  summary.merged_detections += result.merged_detections;
}

}  // namespace

ResultWriter::ResultWriter(const std::string& predictions_path, const std::string& commands_path)
    : predictions_path_(predictions_path), commands_path_(commands_path) {
  open_csv(predictions_, predictions_path, predictions_header);
  open_csv(commands_, commands_path, commands_header);
}

// Every row of the frame is formatted before any is written, so a value that cannot be written
// leaves the file as it was after the previous frame: no torn row, no half frame.
void ResultWriter::write(const FrameResult& result) {
  std::string predictions, commands;
  if (predictions_.is_open()) {
    for (const Prediction& p : result.predictions) {
      try {
        predictions += prediction_row(p);
      } catch (const std::invalid_argument& error) {
        throw std::runtime_error("cannot write the prediction of track " + std::to_string(p.track) + " into " +
                                 predictions_path_ + ": " + error.what());
      }
    }
  }
  if (commands_.is_open()) {
    for (const exchange::ValveCommand& c : result.commands) {
      try {
        commands += command_row(result.frame, c);
      } catch (const std::invalid_argument& error) {
        throw std::runtime_error("cannot write a command for valve " + std::to_string(c.valve) + " into " +
                                 commands_path_ + ": " + error.what());
      }
    }
  }
  if (predictions_.is_open()) {
    predictions_ << predictions;
    predictions_.flush();
    if (!predictions_) throw std::runtime_error("cannot write " + predictions_path_);
  }
  if (commands_.is_open()) {
    commands_ << commands;
    commands_.flush();
    if (!commands_) throw std::runtime_error("cannot write " + commands_path_);
  }
}

RunError::RunError(const std::string& cause, const RunSummary& summary)
    : std::runtime_error(cause + "\n  outputs keep everything decided up to " +
                         (summary.frames > 0 ? "frame " + std::to_string(summary.last_frame) : "the start") +
                         " (" + std::to_string(summary.predictions) + " predictions, " +
                         std::to_string(summary.commands) + " commands); the run is incomplete"),
      summary_(summary) {}

RunSummary run_serve(const DaemonOptions& options) {
  exchange::ExchangeOptions protocol;
  protocol.timeout = std::chrono::duration<double>(options.timeout);
  protocol.valve_count = options.tracker.bar.nozzles;
  const exchange::ExchangeDirectory directory(options.directory, protocol);
  // Before any output is opened (and truncated): stale frames would be tracked as new ones.
  directory.check_fresh_for_serving();
  RunSummary summary;
  try {
    Tracker tracker(options.tracker);
    ResultWriter writer(options.predictions_path, options.commands_path);
    for (long k = 0;; ++k) {
      const std::optional<exchange::Frame> frame = directory.wait_frame_or_end(k);
      if (!frame) break;
      const std::string source = (directory.path() / exchange::frame_file_name(k)).string();
      const FrameResult& result = track_frame(tracker, *frame, source);
      writer.write(result);
      directory.write_nozzle_commands(exchange::NozzleCommands{k, result.commands});
      account(summary, *frame, result);
    }
    summary.live_tracks_at_end = static_cast<long>(tracker.tracks().size());
    summary.measurement_sigma = tracker.measurement_sigma();
  } catch (const std::exception& error) {
    throw RunError(error.what(), summary);
  }
  return summary;
}

RunSummary run_replay(const DaemonOptions& options) {
  RunSummary summary;
  try {
    Tracker tracker(options.tracker);
    ResultWriter writer(options.predictions_path, options.commands_path);
    const exchange::ExchangeDirectory recording(options.directory);
    for (const long index : recording.published_frames()) {
      const exchange::Frame frame = recording.read_frame(index);
      const std::string path = (recording.path() / exchange::frame_file_name(index)).string();
      const FrameResult& result = track_frame(tracker, frame, path);
      writer.write(result);
      account(summary, frame, result);
    }
    summary.live_tracks_at_end = static_cast<long>(tracker.tracks().size());
    summary.measurement_sigma = tracker.measurement_sigma();
  } catch (const std::exception& error) {
    throw RunError(error.what(), summary);
  }
  return summary;
}

std::string describe(const RunSummary& s) {
  return std::to_string(s.frames) + " frames, " + std::to_string(s.detections) + " detections, " +
         std::to_string(s.predictions) + " predictions, " + std::to_string(s.commands) + " valve commands, " +
         std::to_string(s.unpredictable_exits) + " exits too slow to predict, " + std::to_string(s.merged_detections) +
         " coincident detections merged, " + std::to_string(s.live_tracks_at_end) + " tracks still in the window at the end, measurement sigma " +
         exchange::short_number(s.measurement_sigma) + " m";
}

}  // namespace sorter::tracking
