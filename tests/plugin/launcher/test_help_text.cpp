// SPDX-License-Identifier: GPL-3.0-or-later
#include "help_text.h"

#include <catch2/catch.hpp>

#include <stdexcept>
#include <string>

using LAMMPS_NS::add_fix_styles_to_help;

namespace {

std::string padded(const std::string &name, std::size_t width) { return name + std::string(width - name.size(), ' '); }

}  // namespace

TEST_CASE("our styles continue the last row of the fix style list", "[help]") {
  const std::string help = "* Pair styles:\n\ngran\n\n\n* Fix styles\n\n" + padded("adapt", 32) + padded("wall/gran", 32) +
                           "\n\n\n* Compute styles:\n\natom\n";
  const std::string out = add_fix_styles_to_help(help, {"sorter/crossings"});
  CHECK(out == "* Pair styles:\n\ngran\n\n\n* Fix styles\n\n" + padded("adapt", 32) + padded("wall/gran", 32) +
                   padded("sorter/crossings", 32) + "\n\n\n* Compute styles:\n\natom\n");
}

TEST_CASE("a full row of 160 columns starts a new row", "[help]") {
  std::string row;
  for (int i = 0; i < 5; ++i) row += padded("style" + std::to_string(i), 32);
  const std::string help = "* Fix styles\n\n" + row + "\n\n\n";
  const std::string out = add_fix_styles_to_help(help, {"sorter/predict", std::string(40, 'x')});
  CHECK(out == "* Fix styles\n\n" + row + "\n" + padded("sorter/predict", 32) + padded(std::string(40, 'x'), 64) + "\n\n\n");
}

TEST_CASE("a help text without fix styles is refused", "[help]") {
  CHECK_THROWS_AS(add_fix_styles_to_help("* Pair styles:\n\ngran\n", {"sorter/crossings"}), std::runtime_error);
}
