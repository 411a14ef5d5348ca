// SPDX-License-Identifier: GPL-3.0-or-later
#include "fix_sorter_valves.h"

#include "csv_fields.h"
#include "fix_args.h"
#include "gather_rows.h"
#include "valve_actuator.h"

#include "comm.h"
#include "error.h"
#include "modify.h"

#include <mpi.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <stdexcept>

namespace LAMMPS_NS {

using namespace FixConst;

namespace {

constexpr const char *kStyle = "sorter/valves";

}  // namespace

FixSorterValves::FixSorterValves(LAMMPS *lammps, int narg, char **arg) : Fix(lammps, narg, arg) {
  FixArgs args(lmp, kStyle, narg, arg);
  std::string filename;
  int iarg = 3;
  while (iarg < narg) {
    if (args.is(iarg, "file")) {
      filename = args.text(iarg + 1, "file", "a CSV with the columns nozzle, t_open, t_close");
      iarg += 2;
    } else if (args.is(iarg, "actuator")) {
      actuator_id_ = args.text(iarg + 1, "actuator", "the ID of a valve fix (sorter/nozzlebar)");
      iarg += 2;
    } else if (args.is(iarg, "select")) {
      select_column_ = args.text(iarg + 1, "select", "a column name and a value");
      select_value_ = args.text(iarg + 2, "select", "a column name and a value");
      iarg += 3;
    } else {
      args.unknown_keyword(iarg);
    }
  }
  if (filename.empty()) args.fail("expects the keyword 'file FILE' (the valve commands)");
  if (actuator_id_.empty()) args.fail("expects the keyword 'actuator FIX-ID' (the nozzle bar that opens them)");
  std::string problem;
  if (comm->me == 0) {
    try {
      commands_ = read(filename);
    } catch (const std::runtime_error &e) {
      problem = e.what();
    }
  }
  problem = broadcast_text(world, problem);
  if (!problem.empty()) error->all(FLERR, (std::string("Fix sorter/valves: ") + problem).c_str());
  count_ = static_cast<double>(commands_.size());
  MPI_Bcast(&count_, 1, MPI_DOUBLE, 0, world);
  scalar_flag = 1;
  global_freq = 1;
  extscalar = 1;
}

// Rank 0: the commands of `path`, every row or those whose column select_column_ reads
// select_value_. Errors name the file and line.
std::vector<FixSorterValves::Command> FixSorterValves::read(const std::string &path) const {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot read (" + std::strerror(errno) + ")");
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(path + ": empty file, expected a header with nozzle,t_open,t_close");
  const std::vector<std::string> header = split_csv_line(line);
  std::map<std::string, std::size_t> column;
  for (std::size_t i = 0; i < header.size(); ++i) column[header[i]] = i;
  std::vector<std::string> wanted = {"nozzle", "t_open", "t_close"};
  if (!select_column_.empty()) wanted.push_back(select_column_);
  for (const std::string &name : wanted)
    if (!column.count(name)) throw std::runtime_error(path + ":1: no column '" + name + "' in the header");
  std::vector<Command> commands;
  for (long number = 2; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    const std::string where = path + ":" + std::to_string(number) + ": ";
    const std::vector<std::string> fields = split_csv_line(line);
    if (fields.size() != header.size())
      throw std::runtime_error(where + std::to_string(fields.size()) + " fields, expected " +
                               std::to_string(header.size()));
    if (!select_column_.empty() && fields[column.at(select_column_)] != select_value_) continue;
    const auto number_of = [&](const char *name) {
      const std::string &text = fields[column.at(name)];
      double value = 0.0;
      if (!parse_finite(text, value))
        throw std::runtime_error(where + "column " + name + ": expected a finite number, got '" + text + "'");
      return value;
    };
    const double valve = number_of("nozzle");
    const Command c{static_cast<int>(valve), number_of("t_open"), number_of("t_close")};
    if (valve != std::floor(valve) || valve < 0)
      throw std::runtime_error(where + "column nozzle: expected a valve index >= 0, got '" +
                               fields[column.at("nozzle")] + "'");
    if (!(c.t_close >= c.t_open)) throw std::runtime_error(where + "expected t_close >= t_open");
    commands.push_back(c);
  }
  return commands;
}

int FixSorterValves::setmask() { return 0; }

void FixSorterValves::init() {
  const int index = modify->find_fix(actuator_id_.c_str());
  if (index < 0)
    error->all(FLERR, ("Fix sorter/valves: actuator " + actuator_id_ + " is not a fix ID of this run").c_str());
  actuator_ = dynamic_cast<ValveActuator *>(modify->fix[index]);
  if (!actuator_)
    error->all(FLERR, ("Fix sorter/valves: actuator " + actuator_id_ + " (fix " + modify->fix[index]->style +
                       ") does not drive valves; use a sorter/nozzlebar fix")
                          .c_str());
  int bad = -1;
  for (const Command &c : commands_)
    if (c.valve >= actuator_->valve_count()) bad = c.valve;
  MPI_Bcast(&bad, 1, MPI_INT, 0, world);
  if (bad >= 0)
    error->all(FLERR, ("Fix sorter/valves: valve " + std::to_string(bad) + " does not exist: actuator " +
                       actuator_id_ + " has " + std::to_string(actuator_->valve_count()) + " valves")
                          .c_str());
}

// Once, at the first run: rank 0 hands every opening to the bar, which shares them among ranks.
void FixSorterValves::setup(int) {
  if (sent_) return;
  sent_ = true;
  if (comm->me == 0)
    for (const Command &c : commands_) actuator_->schedule_opening(c.valve, c.t_open, c.t_close);
}

// The number of openings read.
double FixSorterValves::compute_scalar() { return count_; }

}  // namespace LAMMPS_NS
