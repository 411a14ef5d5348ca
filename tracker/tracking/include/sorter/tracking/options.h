// SPDX-License-Identifier: GPL-3.0-or-later
// Command line of sorter-tracker: every option, its default and its meaning in one table.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "sorter/tracking/tracker.h"

namespace sorter::tracking {

/// A command line that cannot be run; what() says why.
class UsageError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

enum class Mode { help, serve, replay };

struct DaemonOptions {
  Mode mode = Mode::help;
  std::string directory;         ///< EXCH_DIR (serve) or FRAMES_DIR (replay)
  TrackerParameters tracker;
  std::string predictions_path;  ///< empty: not written
  std::string commands_path;     ///< empty: not written
  double timeout = 60.0;         ///< serve: seconds to wait for the DEM's next frame
  bool quiet = false;
};

/// Parses `sorter-tracker MODE DIR [options]` (arguments without the program name).
/// Throws UsageError naming the offending argument.
DaemonOptions parse_command_line(const std::vector<std::string>& arguments);

/// The --help text: synopsis and every option with its default.
std::string usage_text();

}  // namespace sorter::tracking
