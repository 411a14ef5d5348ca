// SPDX-License-Identifier: GPL-3.0-or-later
#include "sorter/tracking/prediction.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sorter/exchange/text_format.h"

namespace sorter::tracking {

int NozzleBar::nozzle_at(double y) const {
  const double index = std::floor((y - y_min) / pitch());
  // Casting a NaN to int is undefined behaviour, and an infinite y is no position either.
  if (!std::isfinite(y) || std::isnan(index)) {
    throw std::invalid_argument("nozzle_at: y = " + exchange::short_number(y) + " gives no valve index (pitch " +
                                exchange::short_number(pitch()) + " m)");
  }
  return static_cast<int>(std::clamp(index, 0.0, static_cast<double>(nozzles - 1)));
}

void NozzleBar::validate() const {
  if (nozzles < 1) throw std::invalid_argument("the nozzle bar needs at least one nozzle");
  if (!(y_max > y_min) || !std::isfinite(y_min) || !std::isfinite(y_max) || !std::isfinite(pitch())) {
    throw std::invalid_argument("the nozzle bar needs finite y_min < y_max with a finite pitch");
  }
}

std::optional<BarCrossing> predict_bar_crossing(const ExitState& s, const NozzleBar& bar, const BeltFlight& flight,
                                                double min_speed) {
  if (!(s.vx >= min_speed)) return std::nullopt;
  const std::optional<FlightState> at = flight.meet_jets(s.t, s.x, s.y, s.vx, s.vy);
  if (!at) return std::nullopt;
  return BarCrossing{at->t, at->y, bar.nozzle_at(at->y)};
}

ValveScheduler::ValveScheduler(ValveParameters parameters, NozzleBar bar) : parameters_(parameters), bar_(bar) {
  bar_.validate();
  if (!(parameters_.duration > 0.0) || !std::isfinite(parameters_.duration)) {
    throw std::invalid_argument("valve duration must be finite and > 0");
  }
  if (!(parameters_.neighbor_radius >= 0.0) || !std::isfinite(parameters_.neighbor_radius)) {
    throw std::invalid_argument("neighbour radius must be finite and >= 0");
  }
}

void ValveScheduler::schedule(int color, const BarCrossing& crossing, std::vector<exchange::ValveCommand>& out) const {
  if (color != parameters_.eject_color) return;
  const double half = parameters_.duration / 2.0;
  const double t_open = crossing.t - half, t_close = crossing.t + half;
  out.push_back({crossing.nozzle, t_open, t_close});
  if (parameters_.neighbor_radius <= 0.0) return;
  const double left_border = bar_.y_min + crossing.nozzle * bar_.pitch();
  const double offset = crossing.y - left_border;
  if (offset < parameters_.neighbor_radius && crossing.nozzle > 0) {
    out.push_back({crossing.nozzle - 1, t_open, t_close});
  }
  if (bar_.pitch() - offset < parameters_.neighbor_radius && crossing.nozzle < bar_.nozzles - 1) {
    out.push_back({crossing.nozzle + 1, t_open, t_close});
  }
}

}  // namespace sorter::tracking
