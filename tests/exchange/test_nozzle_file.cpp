// SPDX-License-Identifier: GPL-3.0-or-later
#include <catch2/catch.hpp>

#include "sorter/exchange/nozzle_file.h"
#include "sorter/exchange/text_format.h"

using namespace sorter::exchange;
using Catch::Matchers::Contains;

namespace {
// docs/protocol.md, 'Nozzle command files', verbatim.
const char* documented_example =
    "frame 42\n"
    "count 2\n"
    "5 0.3125000 0.3175000\n"
    "6 0.3125000 0.3175000\n";

void require_error(const std::string& text, int line, const std::string& fragment) {
  try {
    parse_nozzle_commands(text, "D/nozzles_00000042.txt");
    FAIL("no error for:\n" << text);
  } catch (const FormatError& e) {
    CHECK(e.line() == static_cast<std::size_t>(line));
    CHECK_THAT(e.what(), Contains("D/nozzles_00000042.txt:" + std::to_string(line) + ":"));
    CHECK_THAT(e.what(), Contains(fragment));
  }
}
}  // namespace

TEST_CASE("nozzle file names follow nozzles_%08d.txt", "[nozzles]") {
  CHECK(nozzle_file_name(42) == "nozzles_00000042.txt");
}

TEST_CASE("the documented example command file parses and formats exactly", "[nozzles]") {
  const NozzleCommands c = parse_nozzle_commands(documented_example, "example");
  CHECK(c.frame == 42);
  REQUIRE(c.commands.size() == 2);
  CHECK(c.commands[0].valve == 5);
  CHECK(c.commands[0].t_open == 0.3125);
  CHECK(c.commands[1].t_close == 0.3175);
  CHECK(format_nozzle_commands(c) == documented_example);
  CHECK(parse_nozzle_commands("frame 0\ncount 0\n", "x").commands.empty());
}

TEST_CASE("unknown valves and malformed lines are errors, never dropped", "[nozzles][errors]") {
  require_error("frame 42\ncount 1\n16 0.1 0.2\n", 3, "from 0 to 15, found 16");
  require_error("frame 42\ncount 1\n-1 0.1 0.2\n", 3, "from 0 to 15");
  require_error("frame 42\ncount 1\n3 0.2 0.1\n", 3, "not before the open time");
  require_error("frame 42\ncount 1\n3 0.1\n", 3, "3 columns");
  require_error("frame 42\ncount 1\n3 0.1 x\n", 3, "close time");
  require_error("frame 42\ncount 2\n3 0.1 0.2\n", 4, "found only 1");
  require_error("frame 42\ncount 0\n3 0.1 0.2\n", 3, "found '3 0.1 0.2'");
  require_error("count 0\n", 1, "'frame <value>'");
  CHECK_NOTHROW(parse_nozzle_commands("frame 1\ncount 1\n31 0.1 0.2\n", "x", 32));
}

TEST_CASE("a command count the file cannot hold is refused at its line before anything is allocated", "[nozzles][errors]") {
  require_error("frame 42\ncount 1000000000\n3 0.1 0.2\n", 2, "'count 1000000000' needs at least 1999999999 bytes");
  require_error("frame 42\ncount 9223372036854775807\n3 0.1 0.2\n", 2, "the file holds only 10 bytes after it");
  require_error("frame 42\ncount 6\n3 0.1 0.2\n", 2, "needs at least 11 bytes");
}
