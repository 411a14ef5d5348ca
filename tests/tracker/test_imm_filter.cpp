// SPDX-License-Identifier: GPL-3.0-or-later
// The interacting multiple model against what it must reduce to, against its Markov chain's
// exact properties, a mode probability worked out by hand, and a manoeuvre it must follow.
#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/LU>
#include <catch2/catch.hpp>

#include "sorter/tracking/imm_filter.h"
#include "test_models.h"

using namespace sorter::tracking;
using testing::camera;
using testing::white_noise;

namespace {

Estimate born_at(double x, double vx) {
  Estimate e;
  e.mean << x, vx, 0.0, 0.0;
  e.covariance = Covariance::Zero();
  e.covariance.diagonal() << 1e-8, 0.09, 1e-8, 0.01;
  return e;
}

}  // namespace

TEST_CASE("the switching probabilities are a Markov chain's: rows of one, composing, stationary", "[imm]") {
  ManoeuvreModel m;
  m.quiet_time = 0.3;
  m.manoeuvre_time = 0.02;
  const InteractingMultipleModelFilter imm(white_noise(0.01), m, camera(1e-4));
  const Eigen::Matrix2d p1 = imm.transition_probabilities(0.005);
  const Eigen::Matrix2d p2 = imm.transition_probabilities(0.012);
  CHECK(p1.row(0).sum() == Approx(1.0));
  CHECK(p1.row(1).sum() == Approx(1.0));
  // For a short step the chance to switch is the rate times the step.
  CHECK(imm.transition_probabilities(1e-6)(0, 1) == Approx(1e-6 / 0.3).epsilon(1e-4));
  CHECK(imm.transition_probabilities(1e-6)(1, 0) == Approx(1e-6 / 0.02).epsilon(1e-4));
  // Chapman-Kolmogorov: two steps are one step of their sum (missed frames cost nothing).
  const Eigen::Matrix2d composed = p1 * p2;
  const Eigen::Matrix2d direct = imm.transition_probabilities(0.017);
  CHECK((composed - direct).cwiseAbs().maxCoeff() < 1e-15);
  // After a long time the chain forgets: the stationary split quiet : manoeuvre = 0.3 : 0.02.
  const Eigen::Matrix2d long_run = imm.transition_probabilities(100.0);
  CHECK(long_run(0, 0) == Approx(0.3 / 0.32));
  CHECK(long_run(1, 0) == Approx(0.3 / 0.32));
  CHECK(imm.stationary_steady_probability() == Approx(0.3 / 0.32));
}

TEST_CASE("two identical models are one Kalman filter", "[imm]") {
  // Mixing two equal Gaussians changes nothing, and equal likelihoods keep the probabilities:
  // the IMM must then be the constant-velocity filter step by step.
  ManoeuvreModel same;
  same.acceleration_density = 0.5;
  const InteractingMultipleModelFilter imm(white_noise(0.5), same, camera(2e-4));
  const KalmanFilter kf(white_noise(0.5), camera(2e-4));
  FilterState s = imm.start(born_at(-0.1, 1.0));
  Estimate e = born_at(-0.1, 1.0);
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 2e-4);
  for (int k = 1; k <= 30; ++k) {
    const double dt = k % 7 == 0 ? 0.01 : 0.005;
    const Position z(-0.1 + 1.02 * 0.005 * k + noise(rng), 0.001 * k + noise(rng));
    const FilterState predicted = imm.predict(s, dt);
    s = imm.update(predicted, imm.innovation(predicted), z);
    e = kf.update(kf.predict(e, dt), z);
    CHECK((s.estimate.mean - e.mean).cwiseAbs().maxCoeff() < 1e-12);
    CHECK((s.estimate.covariance - e.covariance).cwiseAbs().maxCoeff() < 1e-15);
  }
  CHECK(s.probability[0] == Approx(imm.stationary_steady_probability()));
}

TEST_CASE("a mode's probability is its prior times its likelihood, as worked out by hand", "[imm]") {
  ManoeuvreModel m;
  m.acceleration_density = 100.0;
  const InteractingMultipleModelFilter imm(white_noise(0.01), m, camera(1e-4));
  Estimate settled = born_at(0.0, 1.0);  // a track that knows its velocity to 0.1 mm/s
  settled.covariance.diagonal() << 1e-10, 1e-8, 1e-10, 1e-8;
  const FilterState predicted = imm.predict(imm.start(settled), 0.005);
  const Position z(0.0060, 0.0003);
  const FilterState updated = imm.update(predicted, imm.innovation(predicted), z);
  // Independently: N(z; H x_j, H P_j H^T + R) for each predicted mode, times c_j, normalised.
  double weight[2];
  for (int j = 0; j < 2; ++j) {
    const Estimate& e = predicted.modes[static_cast<std::size_t>(j)];
    Eigen::Matrix2d S;
    S << e.covariance(0, 0) + 1e-8, e.covariance(0, 2), e.covariance(2, 0), e.covariance(2, 2) + 1e-8;
    const Eigen::Vector2d r(z.x() - e.mean(0), z.y() - e.mean(2));
    const double density = std::exp(-0.5 * r.dot(S.inverse() * r)) / (2.0 * M_PI * std::sqrt(S.determinant()));
    weight[j] = predicted.probability[static_cast<std::size_t>(j)] * density;
  }
  CHECK(updated.probability[0] == Approx(weight[0] / (weight[0] + weight[1])).epsilon(1e-12));
  CHECK(updated.probability[0] + updated.probability[1] == Approx(1.0));
  // The measurement lies 1 mm off a prediction the steady model holds to 0.1 mm (the
  // manoeuvring one to 2 mm): the manoeuvre explains it.
  CHECK(updated.probability[1] > 0.5);
}

namespace {

// x = -0.1 + v t with v = 1.0 until t = 0.1 s, then v = 0.8 (a body caught by the belt).
double caught_by_the_belt(double t) { return t <= 0.1 ? -0.1 + 1.0 * t : -0.1 + 0.1 + 0.8 * (t - 0.1); }

}  // namespace

TEST_CASE("exact constant velocity is followed exactly, a sudden change is caught and left", "[imm]") {
  const InteractingMultipleModelFilter imm(white_noise(0.01), ManoeuvreModel{}, camera(1e-6));
  FilterState s = imm.start(born_at(-0.1, 1.1));
  double manoeuvre_peak = 0.0;
  for (int k = 1; k <= 60; ++k) {
    const double t = 0.005 * k;
    const FilterState predicted = imm.predict(s, 0.005);
    s = imm.update(predicted, imm.innovation(predicted), Position(caught_by_the_belt(t), 0.0));
    if (k == 20) {  // t = 0.1 s: 20 exact measurements of v = 1.0
      CHECK(s.estimate.mean(1) == Approx(1.0).margin(1e-3));
      CHECK(s.probability[0] > 0.9);
    }
    if (t > 0.1 && t <= 0.15) manoeuvre_peak = std::max(manoeuvre_peak, s.probability[1]);
  }
  CHECK(manoeuvre_peak > 0.9);  // the change is seen as a manoeuvre
  CHECK(s.estimate.mean(1) == Approx(0.8).margin(1e-3));
  CHECK(s.probability[0] > 0.9);  // and left again once the motion is steady
}

TEST_CASE("behind a noisy camera the change is followed faster than by the steady model alone", "[imm]") {
  // With exact centres the steady filter differentiates two positions and is as fast as any
  // (the manoeuvring model, reading a step as an acceleration over the frame, overshoots it
  // in the first frame). Behind a 0.1 mm camera the steady filter has to smooth, over about
  // (sigma^2 / q)^(1/4) = 30 ms, and lags the change; the manoeuvre model does not.
  double imm_error = 0.0, steady_error = 0.0;
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const InteractingMultipleModelFilter imm(white_noise(0.01), ManoeuvreModel{}, camera(1e-4));
    const KalmanFilter steady_only(white_noise(0.01), camera(1e-4));
    FilterState s = imm.start(born_at(-0.1, 1.1));
    Estimate e = born_at(-0.1, 1.1);
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> noise(0.0, 1e-4);
    for (int k = 1; k <= 30; ++k) {
      const double t = 0.005 * k;
      const Position z(caught_by_the_belt(t) + noise(rng), noise(rng));
      const FilterState predicted = imm.predict(s, 0.005);
      s = imm.update(predicted, imm.innovation(predicted), z);
      e = steady_only.update(steady_only.predict(e, 0.005), z);
      if (t > 0.1) {  // the 50 ms after the change
        imm_error += std::fabs(s.estimate.mean(1) - 0.8);
        steady_error += std::fabs(e.mean(1) - 0.8);
      }
    }
  }
  CHECK(imm_error < steady_error);
}

TEST_CASE("the IMM refuses what would give NaN", "[imm]") {
  const InteractingMultipleModelFilter imm(white_noise(0.01), ManoeuvreModel{}, camera(1e-4));
  const FilterState s = imm.start(born_at(0.0, 1.0));
  for (const double dt : {0.0, -0.005, std::nan(""), HUGE_VAL}) {
    CHECK_THROWS_AS(imm.predict(s, dt), std::invalid_argument);
  }
  ManoeuvreModel bad;
  bad.quiet_time = 0.0;
  CHECK_THROWS_AS(InteractingMultipleModelFilter(white_noise(0.01), bad, camera(1e-4)), std::invalid_argument);
  bad = {};
  bad.manoeuvre_time = std::nan("");
  CHECK_THROWS_AS(InteractingMultipleModelFilter(white_noise(0.01), bad, camera(1e-4)), std::invalid_argument);
  bad = {};
  bad.acceleration_density = -1.0;
  CHECK_THROWS_AS(InteractingMultipleModelFilter(white_noise(0.01), bad, camera(1e-4)), std::invalid_argument);
  FilterState broken = s;
  broken.estimate.mean(0) = std::nan("");
  broken.modes[1].mean(0) = std::nan("");
  CHECK_THROWS_AS(imm.predict(broken, 0.005), std::invalid_argument);
}
