// SPDX-License-Identifier: GPL-3.0-or-later
#include "valve_schedule.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "sorter/exchange/text_format.h"

namespace sorter::jet {

ValveSchedule::ValveSchedule(int valves) {
  if (valves < 1) throw std::invalid_argument("a valve schedule needs at least one valve");
  intervals_.resize(static_cast<std::size_t>(valves));
}

std::vector<Opening> ValveSchedule::openings() const {
  std::vector<Opening> all;
  for (std::size_t v = 0; v < intervals_.size(); ++v)
    for (const Interval& i : intervals_[v]) all.push_back({static_cast<int>(v), i.open, i.close});
  return all;
}

ValveSchedule ValveSchedule::restored(int valves, const std::vector<Opening>& openings, long scheduled, long late) {
  ValveSchedule schedule(valves);
  for (const Opening& o : openings) schedule.add(o, -HUGE_VAL);
  schedule.scheduled_ = scheduled;
  schedule.late_ = late;
  return schedule;
}

ValveSchedule::Outcome ValveSchedule::add(const Opening& opening, double now) {
  if (opening.valve < 0 || opening.valve >= valves())
    throw std::out_of_range("valve " + std::to_string(opening.valve) + " does not exist (valves 0 to " +
                            std::to_string(valves() - 1) + ")");
  if (!std::isfinite(opening.open) || !std::isfinite(opening.close) || !(opening.open < opening.close))
    throw std::invalid_argument("an opening needs finite times with open < close");
  ++scheduled_;
  if (opening.close <= now) {
    ++late_;
    return Outcome::expired;
  }
  Interval add{opening.open, opening.close};
  Outcome outcome = Outcome::scheduled;
  if (add.open < now) {
    add.open = now;
    ++late_;
    outcome = Outcome::late;
  }
  // Merge with every interval that overlaps or touches the new one.
  auto& list = intervals_[static_cast<std::size_t>(opening.valve)];
  auto first = std::lower_bound(list.begin(), list.end(), add.open,
                                [](const Interval& i, double t) { return i.close < t; });
  auto last = first;
  while (last != list.end() && last->open <= add.close) {
    add.open = std::min(add.open, last->open);
    add.close = std::max(add.close, last->close);
    ++last;
  }
  first = list.erase(first, last);
  list.insert(first, add);
  return outcome;
}

bool ValveSchedule::is_open(int valve, double t) const {
  const auto& list = intervals_.at(static_cast<std::size_t>(valve));
  return std::any_of(list.begin(), list.end(), [t](const Interval& i) { return i.open <= t && t < i.close; });
}

int ValveSchedule::open_at(double t, std::vector<unsigned char>& flags) {
  flags.assign(intervals_.size(), 0);
  int count = 0;
  for (std::size_t v = 0; v < intervals_.size(); ++v) {
    auto& list = intervals_[v];
    auto ended = std::find_if(list.begin(), list.end(), [t](const Interval& i) { return i.close > t; });
    list.erase(list.begin(), ended);
    if (!list.empty() && list.front().open <= t) {
      flags[v] = 1;
      ++count;
    }
  }
  return count;
}

bool ValveSchedule::idle_after(double t) const {
  return std::all_of(intervals_.begin(), intervals_.end(), [t](const std::vector<Interval>& list) {
    return std::all_of(list.begin(), list.end(), [t](const Interval& i) { return i.close <= t; });
  });
}

std::vector<Opening> read_schedule(const std::string& path, int valves) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open the valve schedule: " + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  const std::string content = text.str();
  sorter::exchange::LineReader reader(content, path);
  std::vector<Opening> openings;
  while (reader.next()) {
    const auto& f = reader.fields();
    if (f.empty() || f[0].front() == '#') continue;
    if (f.size() != 3) reader.fail("expected 'valve t_open t_close', found " + std::to_string(f.size()) + " fields");
    const long valve = reader.integer(f[0], "a valve index");
    if (valve < 0 || valve >= valves)
      reader.fail("valve " + std::to_string(valve) + " does not exist (valves 0 to " + std::to_string(valves - 1) + ")");
    const double t_open = reader.finite_number(f[1], "an opening time [s]");
    const double t_close = reader.finite_number(f[2], "a closing time [s]");
    if (!(t_open < t_close)) reader.fail("expected the closing time after the opening time");
    openings.push_back({static_cast<int>(valve), t_open, t_close});
  }
  return openings;
}

}  // namespace sorter::jet
