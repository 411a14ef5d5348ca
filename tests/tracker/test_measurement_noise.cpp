// SPDX-License-Identifier: GPL-3.0-or-later
// The online estimate of the camera's noise against the noise that was put in, and against the
// successive difference of an accelerating body worked out by hand.
#include <cmath>
#include <random>

#include <catch2/catch.hpp>

#include "sorter/tracking/measurement_noise.h"

using namespace sorter::tracking;

namespace {

// Feeds `triples` triples of one body at constant velocity, measured with N(0, sigma) per axis,
// frames `dt` apart except every third triple, which spans a missed frame (spacing 2 dt).
MeasurementNoiseEstimator feed(double sigma, int triples, std::mt19937& rng,
                               MeasurementNoiseParameters parameters = {}) {
  MeasurementNoiseEstimator estimator(parameters);
  std::normal_distribution<double> noise(0.0, sigma);
  const double dt = 0.005;
  const Position velocity(1.05, -0.02);
  for (int k = 0; k < triples; ++k) {
    const double t1 = 0.01 * k;
    const double t2 = t1 + dt;
    const double t3 = t2 + (k % 3 == 2 ? 2.0 * dt : dt);
    const auto measured = [&](double t) {
      return TimedPosition{t, Position(-0.1 + velocity.x() * t + noise(rng), 0.02 + velocity.y() * t + noise(rng))};
    };
    estimator.add(measured(t1), measured(t2), measured(t3));
    estimator.refresh();  // as the tracker does once per frame
  }
  return estimator;
}

}  // namespace

TEST_CASE("the estimate finds the camera's noise, missed frames included", "[noise]") {
  std::mt19937 rng(7);
  for (const double sigma : {1e-5, 3e-4, 1e-3}) {
    INFO("sigma " << sigma);
    const MeasurementNoiseEstimator e = feed(sigma, 2000, rng);  // 4000 samples, the window
    // The median absolute deviation of 4000 normal samples has a relative sd of about 1.2 % (its
    // asymptotic 1.166 / sqrt(n)); 5 % is four of them.
    CHECK(e.sigma() == Approx(sigma).epsilon(0.05));
    CHECK(e.samples() == 4000);
  }
}

TEST_CASE("before enough samples the prior holds, exact centres give the floor", "[noise]") {
  std::mt19937 rng(3);
  MeasurementNoiseParameters p;
  p.prior_sigma = 2e-4;
  p.min_samples = 200;
  p.refresh_every = 1;
  CHECK(feed(1e-3, 99, rng, p).sigma() == 2e-4);  // 198 samples
  CHECK(feed(1e-3, 100, rng, p).sigma() == Approx(1e-3).epsilon(0.25));
  // Constant velocity measured exactly: the differences are round-off, far below the floor.
  CHECK(feed(0.0, 500, rng, p).sigma() == p.floor_sigma);
}

TEST_CASE("an accelerating body's difference is counted as noise, as worked out by hand", "[noise]") {
  // x = a t^2 / 2 at equal spacing dt: e = x3 - 2 x2 + x1 = a dt^2 exactly, whatever t1, so
  // every sample is a dt^2 / sqrt(6), and the estimate is that over 0.6745.
  const double a = 20.0, dt = 0.005;
  MeasurementNoiseParameters p;
  p.min_samples = 10;
  p.refresh_every = 1;
  MeasurementNoiseEstimator e(p);
  for (int k = 0; k < 20; ++k) {
    const auto at = [&](double t) { return TimedPosition{t, Position(0.5 * a * t * t, 0.0)}; };
    const double t1 = 0.003 * k;
    e.add(at(t1), at(t1 + dt), at(t1 + 2 * dt));
    e.refresh();
  }
  // The 20 y samples are zero and the 20 x samples equal: the element at n / 2 is an x sample.
  CHECK(e.sigma() == Approx(a * dt * dt / std::sqrt(6.0) / 0.6744897501960817).epsilon(1e-9));
}

TEST_CASE("rare outliers barely move the estimate", "[noise]") {
  // 5 % wrong associations, 10 mm off: the median moves to the 52.6 % point of |N| (the 0.5 /
  // 0.95 quantile), 0.7124 / 0.6745 = 1.056 times sigma.
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 3e-4);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  MeasurementNoiseEstimator e{MeasurementNoiseParameters{}};
  for (int k = 0; k < 2000; ++k) {
    const double t = 0.01 * k;
    const auto at = [&](double s) {
      const double wrong = unit(rng) < 0.05 / 3.0 ? 0.01 : 0.0;  // per measurement, so ~5 % of triples
      return TimedPosition{s, Position(s + noise(rng) + wrong, noise(rng) + wrong)};
    };
    e.add(at(t), at(t + 0.005), at(t + 0.01));
    e.refresh();
  }
  CHECK(e.sigma() > 3e-4);
  CHECK(e.sigma() < 3e-4 * 1.12);
}

TEST_CASE("the estimate is recomputed once enough new samples have come", "[noise]") {
  MeasurementNoiseParameters p;
  p.min_samples = 4;
  p.refresh_every = 6;
  MeasurementNoiseEstimator e(p);
  const auto triple = [&](double jitter) {
    return e.add({0.0, Position(0.0, 0.0)}, {0.005, Position(0.005, 0.0)}, {0.01, Position(0.01 + jitter, jitter)});
  };
  triple(1e-3);  // 2 samples: below min_samples
  CHECK_FALSE(e.refresh());
  triple(1e-3);
  triple(1e-3);  // 6 samples since the start
  CHECK(e.refresh());
  CHECK(e.sigma() == Approx(1e-3 / std::sqrt(6.0) / 0.6744897501960817));
  triple(2e-3);
  triple(2e-3);  // 4 new samples: not yet
  CHECK_FALSE(e.refresh());
  CHECK(e.sigma() == Approx(1e-3 / std::sqrt(6.0) / 0.6744897501960817));
}

TEST_CASE("triples the estimate cannot use are skipped, bad parameters refused", "[noise]") {
  MeasurementNoiseParameters p;
  p.min_samples = 1;
  p.refresh_every = 1;
  MeasurementNoiseEstimator e(p);
  const TimedPosition a{0.0, Position(0.0, 0.0)}, b{0.005, Position(0.005, 0.0)};
  CHECK_FALSE(e.add(a, b, b));                                     // no time between the last two
  CHECK_FALSE(e.add(b, a, TimedPosition{0.01, Position(0, 0)}));   // time runs backwards
  CHECK_FALSE(e.add(a, TimedPosition{1e-6, Position(0, 0)}, b));   // spacing ratio beyond 100
  CHECK_FALSE(e.add(a, b, TimedPosition{0.01, Position(std::nan(""), 0.0)}));
  CHECK(e.samples() == 0);
  CHECK(e.sigma() == p.prior_sigma);

  for (const double bad : {0.0, -1e-4, std::nan(""), HUGE_VAL}) {
    MeasurementNoiseParameters q;
    q.prior_sigma = bad;
    CHECK_THROWS_AS(MeasurementNoiseEstimator{q}, std::invalid_argument);
    q = {};
    q.floor_sigma = bad;
    CHECK_THROWS_AS(MeasurementNoiseEstimator{q}, std::invalid_argument);
  }
  MeasurementNoiseParameters q;
  q.window = 0;
  CHECK_THROWS_AS(MeasurementNoiseEstimator{q}, std::invalid_argument);
}

TEST_CASE("a full window waits for a share of it to be renewed: the cost per sample is bounded", "[noise]") {
  MeasurementNoiseParameters p;
  p.window = 100;
  p.min_samples = 1;
  p.refresh_every = 1;
  p.refresh_share = 0.25;
  MeasurementNoiseEstimator e(p);
  const auto triple = [&](double jitter) {
    return e.add({0.0, Position(0.0, 0.0)}, {0.005, Position(0.005, 0.0)}, {0.01, Position(0.01 + jitter, jitter)});
  };
  // Every sample larger than the one before: each renewal moves the median, so a refresh shows.
  double jitter = 1e-4;
  const auto next = [&] { return triple(jitter += 1e-5); };
  for (int k = 0; k < 50; ++k) next();  // 100 samples: the window is full
  CHECK(e.refresh());
  for (int k = 0; k < 12; ++k) next();  // 24 new samples, below a quarter of 100
  CHECK_FALSE(e.refresh());
  const double before = e.sigma();
  next();  // 26
  CHECK(e.refresh());
  CHECK(e.sigma() > before);
  p.refresh_share = 1.5;
  CHECK_THROWS_AS(MeasurementNoiseEstimator(p), std::invalid_argument);
}
