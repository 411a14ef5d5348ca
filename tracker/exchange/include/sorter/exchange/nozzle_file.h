// SPDX-License-Identifier: GPL-3.0-or-later
// The nozzle command file (docs/protocol.md, 'Nozzle command files'): the tracker's answer to one frame.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace sorter::exchange {

struct ValveCommand {
  int valve = 0;        ///< 0 .. valve_count-1
  double t_open = 0.0;  ///< [s]
  double t_close = 0.0; ///< [s], >= t_open
};

struct NozzleCommands {
  long frame = 0;  ///< the frame these commands answer
  std::vector<ValveCommand> commands;
};

constexpr int default_valve_count = 16;

/// "nozzles_%08d.txt"
std::string nozzle_file_name(long frame);

std::string format_nozzle_commands(const NozzleCommands& commands);

/// Parses and validates (valve in range, finite times, close not before open). Throws FormatError.
NozzleCommands parse_nozzle_commands(std::string_view text, const std::string& source,
                                     int valve_count = default_valve_count);

}  // namespace sorter::exchange
