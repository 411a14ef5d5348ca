// SPDX-License-Identifier: GPL-3.0-or-later
#include "sorter/tracking/track_manager.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sorter::tracking {

BeltSpeedEstimate::BeltSpeedEstimate(double initial_guess, int history)
    : recent_(static_cast<std::size_t>(std::max(history, 1))), guess_(initial_guess) {
  if (!std::isfinite(initial_guess)) throw std::invalid_argument("belt speed guess must be finite");
}

void BeltSpeedEstimate::add(double vx) {
  if (!std::isfinite(vx)) return;
  recent_[next_] = vx;
  next_ = (next_ + 1) % recent_.size();
  filled_ = std::min(filled_ + 1, recent_.size());
  scratch_.assign(recent_.begin(), recent_.begin() + static_cast<std::ptrdiff_t>(filled_));
  const auto middle = scratch_.begin() + static_cast<std::ptrdiff_t>(filled_ / 2);
  std::nth_element(scratch_.begin(), middle, scratch_.end());
  guess_ = *middle;
}

void Track::vote(int color) {
  for (auto& [c, count] : color_votes) {
    if (c == color) {
      ++count;
      return;
    }
  }
  color_votes.emplace_back(color, 1);
}

void Track::remember(double t, const Position& z) {
  std::rotate(recent.begin(), recent.begin() + 1, recent.end());
  recent.back() = {t, z};
}

int Track::majority_color() const {
  int best = -1, best_count = 0;
  for (const auto& [c, count] : color_votes) {
    if (count > best_count || (count == best_count && c < best)) {
      best = c;
      best_count = count;
    }
  }
  return best;
}

TrackManager::TrackManager(TrackManagementParameters parameters, const MotionFilter& filter)
    : parameters_(parameters), filter_(filter), speed_(parameters.belt_speed, parameters.speed_history) {
  if (parameters_.confirm_hits < 1) throw std::invalid_argument("confirm hits must be >= 1");
  if (parameters_.max_misses < 0) throw std::invalid_argument("max misses must be >= 0");
  if (!(parameters_.initial_speed_sigma_x > 0.0) || !(parameters_.initial_speed_sigma_y > 0.0)) {
    throw std::invalid_argument("initial velocity uncertainties must be > 0");
  }
  if (!std::isfinite(parameters_.window_x_max)) throw std::invalid_argument("window x max must be finite");
}

const std::vector<Innovation>& TrackManager::predict(double time) {
  predicted_.resize(tracks_.size());
  innovations_.resize(tracks_.size());
  for (std::size_t t = 0; t < tracks_.size(); ++t) {
    predicted_[t] = filter_.predict(tracks_[t].state, time - tracks_[t].last_time);
    innovations_[t] = filter_.innovation(predicted_[t]);
  }
  return innovations_;
}

void TrackManager::apply(long frame, double time, const std::vector<Measurement>& measurements,
                         const std::vector<int>& measurement_of_track, const std::vector<int>& track_of_measurement,
                         std::vector<Track>& exited) {
  // The tracks kept are compacted in place, in their order: most stay where they are.
  std::size_t kept = 0;
  const auto keep = [&](std::size_t t) {
    if (kept != t) tracks_[kept] = std::move(tracks_[t]);
    ++kept;
  };
  for (std::size_t t = 0; t < tracks_.size(); ++t) {
    Track& track = tracks_[t];
    const int m = measurement_of_track[t];
    if (m >= 0) {
      track.state = filter_.update(predicted_[t], innovations_[t], measurements[m].position);
      track.last_time = time;
      track.last_frame = frame;
      track.last_row = measurements[m].row;
      ++track.hits;
      track.consecutive_misses = 0;
      track.vote(measurements[m].color);
      track.remember(time, measurements[m].position);
      if (track.hits >= parameters_.confirm_hits) track.confirmed = true;
      keep(t);
      continue;
    }
    ++track.consecutive_misses;
    if (predicted_[t].estimate.mean(0) > parameters_.window_x_max) {
      if (track.confirmed) {
        speed_.add(track.state.estimate.mean(1));
        exited.push_back(std::move(track));
      }
      continue;
    }
    const int allowed_misses = track.confirmed ? parameters_.max_misses : 0;
    if (track.consecutive_misses <= allowed_misses) keep(t);
  }
  tracks_.resize(kept);

  const double vx = speed_.guess();
  const double sigma2 = filter_.measurement_sigma() * filter_.measurement_sigma();
  for (std::size_t m = 0; m < measurements.size(); ++m) {
    if (track_of_measurement[m] >= 0) continue;
    Track track;
    track.id = next_id_++;
    Estimate initial;
    initial.mean << measurements[m].position.x(), vx, measurements[m].position.y(), 0.0;
    initial.covariance = Covariance::Zero();
    initial.covariance.diagonal() << sigma2, parameters_.initial_speed_sigma_x * parameters_.initial_speed_sigma_x,
        sigma2, parameters_.initial_speed_sigma_y * parameters_.initial_speed_sigma_y;
    track.state = filter_.start(initial);
    track.last_time = time;
    track.last_frame = frame;
    track.last_row = measurements[m].row;
    track.hits = 1;
    track.confirmed = parameters_.confirm_hits <= 1;
    track.vote(measurements[m].color);
    track.remember(time, measurements[m].position);
    tracks_.push_back(std::move(track));
  }
}

}  // namespace sorter::tracking
