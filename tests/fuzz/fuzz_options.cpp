// SPDX-License-Identifier: GPL-3.0-or-later
// sorter-tracker's command line and its settings files (@FILE) on arbitrary input: the parser
// returns options or throws UsageError, nothing else, and whatever it accepts builds a tracker.
// The first byte chooses: even, the rest are arguments separated by NUL bytes; odd, the rest is
// a settings file given as `replay frames @FILE`.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "sorter/tracking/options.h"
#include "sorter/tracking/tracker.h"

namespace tracking = sorter::tracking;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string rest(reinterpret_cast<const char*>(data) + 1, size - 1);
  std::vector<std::string> arguments;
  std::string settings;
  if (data[0] % 2 == 0) {
    std::size_t start = 0;
    for (std::size_t end; (end = rest.find('\0', start)) != std::string::npos; start = end + 1)
      arguments.push_back(rest.substr(start, end - start));
    arguments.push_back(rest.substr(start));
  } else {
    settings = "/tmp/sorter-fuzz-settings-" + std::to_string(::getpid());
    std::ofstream(settings, std::ios::binary) << rest;
    arguments = {"replay", "frames", "@" + settings};
  }
  try {
    const tracking::DaemonOptions options = tracking::parse_command_line(arguments);
    if (options.mode != tracking::Mode::help) tracking::Tracker{options.tracker};
  } catch (const tracking::UsageError&) {
  }
  if (!settings.empty()) std::remove(settings.c_str());
  return 0;
}
