// SPDX-License-Identifier: GPL-3.0-or-later
#include "crossings_file.h"

#include "csv_fields.h"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <utility>
#include <vector>

namespace LAMMPS_NS {

BeltEndSpeed mean_crossing_speed(const std::string &path, double plane_x) {
  std::ifstream in(path);
  if (!in) throw CrossingsFileError(path + ": cannot read (" + std::strerror(errno) + ")");

  std::string line;
  if (!std::getline(in, line)) throw CrossingsFileError(path + ": empty file, expected the header of sorter/crossings");
  const std::vector<std::string> header = split_csv_line(line);
  std::map<std::string, std::size_t> column;
  for (std::size_t i = 0; i < header.size(); ++i) column[header[i]] = i;
  for (const char *name : {"id", "clump", "dim", "plane", "direction", "t", "vx"})
    if (!column.count(name))
      throw CrossingsFileError(path + ":1: no column '" + name + "', expected the header of sorter/crossings");

  std::map<std::pair<long, long>, std::pair<double, double>> first;  // (clump, id) -> (t, vx)
  long line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty() || is_comment_line(line)) continue;
    const std::vector<std::string> fields = split_csv_line(line);
    if (fields.size() != header.size())
      throw CrossingsFileError(path + ":" + std::to_string(line_number) + ": " + std::to_string(fields.size()) +
                               " fields, expected " + std::to_string(header.size()));
    const auto number = [&](const char *name) {
      const std::string &text = fields[column.at(name)];
      double value = 0.0;
      if (!parse_finite(text, value))
        throw CrossingsFileError(path + ":" + std::to_string(line_number) + ": column " + name +
                                 ": expected a number, got '" + text + "'");
      return value;
    };
    if (fields[column.at("dim")] != "x" || std::fabs(number("plane") - plane_x) > 1e-9 || number("direction") <= 0)
      continue;
    const std::pair<long, long> body{static_cast<long>(number("clump")), static_cast<long>(number("id"))};
    const double t = number("t"), vx = number("vx");
    const auto it = first.find(body);
    if (it == first.end() || t < it->second.first) first[body] = {t, vx};
  }
  if (first.empty())
    throw CrossingsFileError(path + ": no forward crossing of the plane x = " + std::to_string(plane_x));
  double sum = 0.0;
  for (const auto &entry : first) sum += entry.second.second;
  return {sum / static_cast<double>(first.size()), static_cast<long>(first.size())};
}

}  // namespace LAMMPS_NS
