// SPDX-License-Identifier: GPL-3.0-or-later
// The nozzle command parser (docs/protocol.md, "Nozzle command files") on arbitrary bytes: it
// returns commands for existing valves with finite times, close not before open, or throws
// FormatError, nothing else.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "sorter/exchange/nozzle_file.h"
#include "sorter/exchange/text_format.h"

namespace exchange = sorter::exchange;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  constexpr int valves = 16;
  try {
    const exchange::NozzleCommands commands = exchange::parse_nozzle_commands(text, "fuzz", valves);
    for (const exchange::ValveCommand& c : commands.commands) {
      if (c.valve < 0 || c.valve >= valves || !std::isfinite(c.t_open) || !std::isfinite(c.t_close) ||
          c.t_close < c.t_open) {
        std::abort();
      }
    }
  } catch (const exchange::FormatError&) {
  }
  return 0;
}
