// SPDX-License-Identifier: GPL-3.0-or-later
#include "help_text.h"

#include <sstream>
#include <stdexcept>

namespace LAMMPS_NS {

namespace {

constexpr std::size_t kLineWidth = 160;

// LIGGGHTS' LAMMPS::print_style: names padded to 32, 64 or 128 columns.
std::size_t column_width(std::size_t length) {
  if (length < 32) return 32;
  if (length < 64) return 64;
  return 128;
}

}  // namespace

std::string add_fix_styles_to_help(const std::string &help, const std::vector<std::string> &styles) {
  std::vector<std::string> lines;
  std::istringstream in(help);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  const bool trailing_newline = !help.empty() && help.back() == '\n';

  std::size_t header = 0;
  while (header < lines.size() && lines[header] != "* Fix styles") ++header;
  if (header == lines.size()) throw std::runtime_error("LIGGGHTS' help text has no \"* Fix styles\" list");

  // The list is a blank line, rows of names, and a blank line.
  std::size_t end = header + 2;
  while (end < lines.size() && !lines[end].empty()) ++end;
  std::vector<std::string> rows(lines.begin() + static_cast<long>(header) + 2, lines.begin() + static_cast<long>(end));
  std::size_t pos = rows.empty() ? kLineWidth : rows.back().size();
  for (const std::string &style : styles) {
    if (pos + style.size() > kLineWidth) {
      rows.emplace_back();
      pos = 0;
    }
    const std::size_t width = column_width(style.size());
    rows.back() += style + std::string(width - style.size(), ' ');
    pos += width;
  }

  std::string out;
  for (std::size_t i = 0; i < header + 2 && i < lines.size(); ++i) out += lines[i] + "\n";
  if (lines.size() == header + 1) out += "\n";
  for (const std::string &row : rows) out += row + "\n";
  for (std::size_t i = end; i < lines.size(); ++i) out += lines[i] + (i + 1 < lines.size() || trailing_newline ? "\n" : "");
  return out;
}

}  // namespace LAMMPS_NS
