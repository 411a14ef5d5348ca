// SPDX-License-Identifier: GPL-3.0-or-later
// sorter-tracker: the predictive tracker daemon (serve) and offline replay.
#include <iostream>
#include <string>
#include <vector>

#include "sorter/tracking/daemon.h"
#include "sorter/tracking/options.h"

int main(int argc, char** argv) {
  using namespace sorter::tracking;
  DaemonOptions options;
  try {
    options = parse_command_line(std::vector<std::string>(argv + 1, argv + argc));
  } catch (const UsageError& error) {
    std::cerr << "sorter-tracker: " << error.what() << '\n';
    return 2;
  }
  if (options.mode == Mode::help) {
    std::cout << usage_text();
    return 0;
  }
  try {
    const RunSummary summary = options.mode == Mode::serve ? run_serve(options) : run_replay(options);
    if (!options.quiet) std::cerr << "sorter-tracker: " << describe(summary) << '\n';
  } catch (const std::exception& error) {
    std::cerr << "sorter-tracker: error: " << error.what() << '\n';
    return 1;
  }
  return 0;
}
