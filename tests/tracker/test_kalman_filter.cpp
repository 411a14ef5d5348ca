// SPDX-License-Identifier: GPL-3.0-or-later
// The constant-velocity Kalman filter against steps computed by hand.
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <catch2/catch.hpp>

#include "sorter/tracking/kalman_filter.h"

using namespace sorter::tracking;

namespace {

// q = 2, sigma = 1, dt = 0.5, P0 = I: numbers that are easy to do by hand.
KalmanFilter hand_filter() {
  ConstantVelocityModel motion;
  motion.acceleration_density_x = 2.0;
  motion.acceleration_density_y = 2.0;
  PositionMeasurementModel measurement;
  measurement.sigma = 1.0;
  return KalmanFilter(motion, measurement);
}

}  // namespace

TEST_CASE("process noise is the continuous white-noise-acceleration form", "[kalman]") {
  ConstantVelocityModel model;
  model.acceleration_density_x = 2.0;
  model.acceleration_density_y = 3.0;
  const Covariance q = model.process_noise(0.5);
  // q [[dt^3/3, dt^2/2], [dt^2/2, dt]]
  CHECK(q(0, 0) == Approx(2.0 * 0.125 / 3.0));
  CHECK(q(0, 1) == Approx(2.0 * 0.125));
  CHECK(q(1, 1) == Approx(2.0 * 0.5));
  CHECK(q(2, 2) == Approx(3.0 * 0.125 / 3.0));
  CHECK(q(2, 3) == Approx(3.0 * 0.125));
  CHECK(q(3, 3) == Approx(3.0 * 0.5));
  CHECK(q(0, 2) == 0.0);
  CHECK(q(1, 3) == 0.0);
}

TEST_CASE("prediction step by hand", "[kalman]") {
  const KalmanFilter filter = hand_filter();
  Estimate e;
  e.mean << 1.0, 2.0, 3.0, -1.0;
  e.covariance = Covariance::Identity();
  const Estimate p = filter.predict(e, 0.5);
  CHECK(p.mean(0) == Approx(2.0));
  CHECK(p.mean(1) == Approx(2.0));
  CHECK(p.mean(2) == Approx(2.5));
  CHECK(p.mean(3) == Approx(-1.0));
  // A P A^T = [[1.25, 0.5], [0.5, 1]] plus Q = [[1/12, 1/4], [1/4, 1]].
  CHECK(p.covariance(0, 0) == Approx(4.0 / 3.0));
  CHECK(p.covariance(0, 1) == Approx(0.75));
  CHECK(p.covariance(1, 0) == Approx(0.75));
  CHECK(p.covariance(1, 1) == Approx(2.0));
  CHECK(p.covariance(2, 2) == Approx(4.0 / 3.0));
  CHECK(p.covariance(0, 2) == 0.0);
}

TEST_CASE("update step by hand", "[kalman]") {
  const KalmanFilter filter = hand_filter();
  Estimate e;
  e.mean << 1.0, 2.0, 3.0, -1.0;
  e.covariance = Covariance::Identity();
  const Estimate predicted = filter.predict(e, 0.5);
  const Innovation s = filter.innovation(predicted);
  CHECK(s.covariance(0, 0) == Approx(7.0 / 3.0));
  CHECK(s.covariance(0, 1) == Approx(0.0).margin(1e-15));
  const Position z(3.0, 1.8);  // residuals 1 and -0.7
  CHECK(s.squared_distance(z) == Approx((1.0 + 0.49) * 3.0 / 7.0));

  const Estimate u = filter.update(predicted, s, z);
  // K = [4/3, 3/4] / (7/3) = [4/7, 9/28] per axis.
  CHECK(u.mean(0) == Approx(2.0 + 4.0 / 7.0));
  CHECK(u.mean(1) == Approx(2.0 + 9.0 / 28.0));
  CHECK(u.mean(2) == Approx(2.5 - 0.7 * 4.0 / 7.0));
  CHECK(u.mean(3) == Approx(-1.0 - 0.7 * 9.0 / 28.0));
  CHECK(u.covariance(0, 0) == Approx(4.0 / 7.0));
  CHECK(u.covariance(0, 1) == Approx(9.0 / 28.0));
  CHECK(u.covariance(1, 1) == Approx(2.0 - 27.0 / 112.0));
  CHECK(u.covariance(2, 2) == Approx(4.0 / 7.0));
}

TEST_CASE("prediction and update equal the dense matrix products on a correlated covariance", "[kalman]") {
  // The filter works by rows and columns; the textbook forms, written out with full matrices,
  // must give the same on a covariance with every cross term (x with y, as the IMM's mixtures
  // make them).
  ConstantVelocityModel motion;
  motion.acceleration_density_x = 0.7;
  motion.acceleration_density_y = 0.2;
  PositionMeasurementModel measurement;
  measurement.sigma = 0.3;
  const KalmanFilter filter(motion, measurement);
  Eigen::Matrix4d root;
  root << 1.0, 0.2, -0.3, 0.1, 0.0, 0.8, 0.4, -0.2, 0.0, 0.0, 1.2, 0.5, 0.0, 0.0, 0.0, 0.6;
  Estimate e;
  e.mean << 0.1, 1.05, -0.02, 0.03;
  e.covariance = root.transpose() * root;  // symmetric positive definite, no zero entry
  const double dt = 0.004;

  Eigen::Matrix4d a = Eigen::Matrix4d::Identity();
  a(0, 1) = a(2, 3) = dt;
  const Estimate predicted = filter.predict(e, dt);
  CHECK((predicted.mean - a * e.mean).norm() < 1e-15);
  const Eigen::Matrix4d dense_p = a * e.covariance * a.transpose() + motion.process_noise(dt);
  CHECK((predicted.covariance - dense_p).norm() < 1e-14);
  CHECK(predicted.covariance == predicted.covariance.transpose());

  Eigen::Matrix<double, 2, 4> h = Eigen::Matrix<double, 2, 4>::Zero();
  h(0, 0) = h(1, 2) = 1.0;
  const Eigen::Matrix2d r = Eigen::Matrix2d::Identity() * 0.09;
  const Position z(0.11, -0.015);
  const Eigen::Matrix2d s = h * dense_p * h.transpose() + r;
  const Eigen::Matrix<double, 4, 2> k = dense_p * h.transpose() * s.inverse();
  const Eigen::Matrix4d i_kh = Eigen::Matrix4d::Identity() - k * h;
  const Estimate updated = filter.update(predicted, z);
  CHECK((updated.mean - (a * e.mean + k * (z - h * a * e.mean))).norm() < 1e-14);
  CHECK((updated.covariance - (i_kh * dense_p * i_kh.transpose() + k * r * k.transpose())).norm() < 1e-14);
  CHECK(updated.covariance == updated.covariance.transpose());
}

TEST_CASE("the time step comes from the frames and composes exactly", "[kalman]") {
  const KalmanFilter filter = hand_filter();
  Estimate e;
  e.mean << 0.0, 1.1, 0.0, 0.05;
  e.covariance = Covariance::Identity() * 1e-4;
  const Estimate once = filter.predict(e, 0.005);
  const Estimate twice = filter.predict(filter.predict(e, 0.002), 0.003);
  CHECK((once.mean - twice.mean).norm() < 1e-15);
  CHECK((once.covariance - twice.covariance).norm() < 1e-15);

  CHECK_THROWS_AS(filter.predict(e, 0.0), std::invalid_argument);
  CHECK_THROWS_AS(filter.predict(e, -0.005), std::invalid_argument);
  CHECK_THROWS_AS(filter.predict(e, std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
  CHECK_THROWS_AS(filter.update(e, Position(std::nan(""), 0.0)), std::invalid_argument);
}

TEST_CASE("a state that is not finite never leaves the filter", "[kalman]") {
  const KalmanFilter filter = hand_filter();
  Estimate e;
  e.mean << 0.0, std::nan(""), 0.0, 0.05;
  CHECK_THROWS_WITH(filter.predict(e, 0.005), Catch::Contains("state is not finite"));
  e.mean << 0.0, 1.1, 0.0, 0.05;
  Innovation corrupted = filter.innovation(e);
  corrupted.predicted.x() = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(filter.update(e, corrupted, Position(0.0, 0.0)), Catch::Contains("state is not finite"));
}

TEST_CASE("Joseph-form covariance stays symmetric positive definite on stiff cases", "[kalman]") {
  // A near-exact camera (sigma 1 nm) against a vague prior (1 m, 100 m/s), irregular steps
  // from 1 µs to 50 ms, and a process noise nine decades apart between the axes.
  ConstantVelocityModel motion;
  motion.acceleration_density_x = 1e-6;
  motion.acceleration_density_y = 1e3;
  PositionMeasurementModel measurement;
  measurement.sigma = 1e-9;
  const KalmanFilter filter(motion, measurement);
  Estimate e;
  e.covariance.diagonal() << 1.0, 1e4, 1.0, 1e4;
  double t = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const double dt = (k % 3 == 0) ? 1e-6 : (k % 3 == 1 ? 0.05 : 0.005);
    t += dt;
    e = filter.update(filter.predict(e, dt), Position(1.1 * t, 0.01 * std::sin(t)));
    REQUIRE(e.covariance.isApprox(e.covariance.transpose(), 0.0));
    REQUIRE(e.covariance.llt().info() == Eigen::Success);
    REQUIRE(e.mean.allFinite());
  }
  CHECK(e.mean(1) == Approx(1.1).epsilon(1e-6));
}
