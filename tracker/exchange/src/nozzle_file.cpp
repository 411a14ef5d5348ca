// SPDX-License-Identifier: GPL-3.0-or-later
#include "sorter/exchange/nozzle_file.h"

#include <cstdio>

#include "sorter/exchange/text_format.h"

namespace sorter::exchange {

namespace {
constexpr int time_decimals = 7;  // 0.1 µs: a valve's switching time is ~1 ms
}

std::string nozzle_file_name(long frame) {
  char name[32];
  std::snprintf(name, sizeof name, "nozzles_%08ld.txt", frame);
  return name;
}

std::string format_nozzle_commands(const NozzleCommands& commands) {
  std::string out = "frame " + std::to_string(commands.frame) + "\n";
  out += "count " + std::to_string(commands.commands.size()) + "\n";
  for (const ValveCommand& c : commands.commands) {
    out += std::to_string(c.valve);
    out += ' ';
    out += format_fixed(c.t_open, time_decimals);
    out += ' ';
    out += format_fixed(c.t_close, time_decimals);
    out += '\n';
  }
  return out;
}

NozzleCommands parse_nozzle_commands(std::string_view text, const std::string& source, int valve_count) {
  LineReader reader(text, source);
  NozzleCommands result;
  result.frame = reader.integer(reader.expect_keyword_line("frame"), "the frame number");
  if (result.frame < 0) reader.fail("expected a frame number >= 0");
  const long count = reader.integer(reader.expect_keyword_line("count"), "the command count");
  if (count < 0) reader.fail("expected a command count >= 0");
  reader.expect_room_for(count, "command lines");

  result.commands.reserve(static_cast<std::size_t>(count));  // bounded by the text's size now
  for (long row = 0; row < count; ++row) {
    if (!reader.next()) {
      reader.fail("expected " + std::to_string(count) + " command lines (header 'count " + std::to_string(count) +
                  "'), found only " + std::to_string(row));
    }
    const auto& f = reader.fields();
    if (f.size() != 3) {
      reader.fail("expected 3 columns (valve open_time close_time), found " + std::to_string(f.size()));
    }
    ValveCommand c;
    const long valve = reader.integer(f[0], "the valve index");
    if (valve < 0 || valve >= valve_count) {
      reader.fail("expected a valve index from 0 to " + std::to_string(valve_count - 1) + ", found " +
                  std::to_string(valve));
    }
    c.valve = static_cast<int>(valve);
    c.t_open = reader.finite_number(f[1], "the open time [s]");
    c.t_close = reader.finite_number(f[2], "the close time [s]");
    if (c.t_close < c.t_open) reader.fail("expected the close time not before the open time");
    result.commands.push_back(c);
  }
  reader.expect_end("after " + std::to_string(count) + " command lines");
  return result;
}

}  // namespace sorter::exchange
