// SPDX-License-Identifier: GPL-3.0-or-later
#include "departure_record.h"

#include "csv_fields.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>

namespace LAMMPS_NS {

const char *const kDepartureHeader =
    "id,step,t,clump_type,type,color,mass,x,y,z,vx,vy,vz,omegax,omegay,omegaz,angmomx,angmomy,angmomz,"
    "quatw,quati,quatj,quatk";

namespace {

constexpr int kColumns = kDepartureRowWidth;

void put(std::string &line, double value) {
  char text[32];
  std::snprintf(text, sizeof text, ",%.17g", value);
  line += text;
}

}  // namespace

std::string departure_line(const Departure &d) {
  char text[128];
  std::snprintf(text, sizeof text, "%ld,%ld,%.17g,%d,%d,%d", d.id, d.step, d.t, d.clump_type, d.type, d.color);
  std::string line = text;
  put(line, d.mass);
  for (const double *vector : {d.x, d.v, d.omega, d.angmom})
    for (int k = 0; k < 3; ++k) put(line, vector[k]);
  for (int k = 0; k < 4; ++k) put(line, d.quat[k]);
  line += '\n';
  return line;
}

void departure_to_row(const Departure &d, double *row) {
  int k = 0;
  row[k++] = static_cast<double>(d.id);
  row[k++] = static_cast<double>(d.step);
  row[k++] = d.t;
  row[k++] = d.clump_type;
  row[k++] = d.type;
  row[k++] = d.color;
  row[k++] = d.mass;
  for (const double *vector : {d.x, d.v, d.omega, d.angmom})
    for (int i = 0; i < 3; ++i) row[k++] = vector[i];
  for (int i = 0; i < 4; ++i) row[k++] = d.quat[i];
}

Departure departure_from_row(const double *row) {
  Departure d{};
  int k = 0;
  d.id = static_cast<long>(row[k++]);
  d.step = static_cast<long>(row[k++]);
  d.t = row[k++];
  d.clump_type = static_cast<int>(row[k++]);
  d.type = static_cast<int>(row[k++]);
  d.color = static_cast<int>(row[k++]);
  d.mass = row[k++];
  for (double *vector : {d.x, d.v, d.omega, d.angmom})
    for (int i = 0; i < 3; ++i) vector[i] = row[k++];
  for (int i = 0; i < 4; ++i) d.quat[i] = row[k++];
  return d;
}

std::vector<Departure> read_departures(const std::string &path) {
  std::ifstream in(path);
  if (!in) throw DepartureRecordError(path + ": cannot read (" + std::strerror(errno) + ")");
  std::string line;
  if (!std::getline(in, line) || line != kDepartureHeader)
    throw DepartureRecordError(path + ":1: expected the header of fix sorter/departures: " + kDepartureHeader);
  std::vector<Departure> rows;
  for (long number = 2; std::getline(in, line); ++number) {
    if (line.empty() || is_comment_line(line)) continue;
    const std::string where = path + ":" + std::to_string(number) + ": ";
    const std::vector<std::string> fields = split_csv_line(line);
    if (fields.size() != kColumns)
      throw DepartureRecordError(where + std::to_string(fields.size()) + " fields, expected " +
                                 std::to_string(kColumns));
    int column = 0;
    const auto number_at = [&](bool whole) {
      const std::string &text = fields[column++];
      double value = 0.0;
      if (!parse_finite(text, value) || (whole && value != std::floor(value)))
        throw DepartureRecordError(where + "column " + std::to_string(column) + ": expected " +
                                   (whole ? "a whole number" : "a finite number") + ", got '" + text + "'");
      return value;
    };
    Departure d{};
    d.id = static_cast<long>(number_at(true));
    d.step = static_cast<long>(number_at(true));
    d.t = number_at(false);
    d.clump_type = static_cast<int>(number_at(true));
    d.type = static_cast<int>(number_at(true));
    d.color = static_cast<int>(number_at(true));
    d.mass = number_at(false);
    for (double *vector : {d.x, d.v, d.omega, d.angmom})
      for (int k = 0; k < 3; ++k) vector[k] = number_at(false);
    for (int k = 0; k < 4; ++k) d.quat[k] = number_at(false);
    if (!(d.mass > 0.0)) throw DepartureRecordError(where + "expected a mass > 0");
    if (!rows.empty() && d.step < rows.back().step)
      throw DepartureRecordError(where + "step " + std::to_string(d.step) + " comes after step " +
                                 std::to_string(rows.back().step) + ": expected rows in step order");
    rows.push_back(d);
  }
  return rows;
}

}  // namespace LAMMPS_NS
