// SPDX-License-Identifier: GPL-3.0-or-later
// The belt-relaxation model against the closed-form relaxation it describes, its process noise
// against an independent integration and its constant-velocity limit, and its ride to the belt
// end against the closed-form position.
#include <cmath>

#include <Eigen/Cholesky>
#include <catch2/catch.hpp>

#include "sorter/tracking/relaxation_filter.h"
#include "test_models.h"

using namespace sorter::tracking;
using testing::camera;
using testing::white_noise;

namespace {

// A body landing at vx0 = 0.6 m/s and vy0 = 0.05 m/s on a belt at u = 1.1 m/s, relaxing with
// tau: x(t) = x0 + u t + (vx0 - u) tau (1 - e^(-t/tau)), y(t) = y0 + vy0 tau (1 - e^(-t/tau)).
struct Landing {
  double tau = 0.05, u = 1.1, x0 = -0.1, y0 = 0.01, vx0 = 0.6, vy0 = 0.05;
  double g(double t) const { return tau * (1.0 - std::exp(-t / tau)); }
  double x(double t) const { return x0 + u * t + (vx0 - u) * g(t); }
  double y(double t) const { return y0 + vy0 * g(t); }
  double vx(double t) const { return u + (vx0 - u) * std::exp(-t / tau); }
  double vy(double t) const { return vy0 * std::exp(-t / tau); }
};

}  // namespace

TEST_CASE("an exact relaxing trajectory is followed exactly", "[relaxation]") {
  const Landing body;
  const RelaxationFilter filter(white_noise(1e-6), body.tau, body.u, camera(1e-7));
  Estimate e;
  e.mean << body.x0, body.u, body.y0, 0.0;  // born with the belt's velocity, as the tracker does
  e.covariance = Covariance::Zero();
  e.covariance.diagonal() << 1e-14, 0.09, 1e-14, 0.01;
  FilterState s = filter.start(e);
  for (int k = 1; k <= 40; ++k) {
    const double t = 0.005 * k;
    const FilterState predicted = filter.predict(s, 0.005);
    s = filter.update(predicted, filter.innovation(predicted), Position(body.x(t), body.y(t)));
  }
  const double t = 0.2;
  CHECK(s.estimate.mean(0) == Approx(body.x(t)).margin(1e-9));
  CHECK(s.estimate.mean(1) == Approx(body.vx(t)).margin(1e-5));
  CHECK(s.estimate.mean(3) == Approx(body.vy(t)).margin(1e-5));
  // and predicted a step ahead without a measurement, exactly the closed form
  const FilterState ahead = filter.predict(s, 0.005);
  CHECK(ahead.estimate.mean(0) == Approx(body.x(t + 0.005)).margin(1e-9));
  CHECK(ahead.estimate.mean(1) == Approx(body.vx(t + 0.005)).margin(1e-5));
}

TEST_CASE("the process noise is the integrated relaxing velocity's, and constant velocity's for a long tau",
          "[relaxation]") {
  // Independent: v(s) = integral of e^(-(dt - r)/tau) dW(r), x = integral of v; by Ito,
  // Cov = q integral over r in [0, dt] of a(r) a(r)^T dr with a(r) = (tau (1 - e^(-(dt-r)/tau)), e^(-(dt-r)/tau)),
  // integrated here by the midpoint rule on 200,000 panels.
  const double tau = 0.08, dt = 0.012, q = 0.7;
  const RelaxationFilter filter(white_noise(q), tau, 1.1, camera(1e-4));
  const Covariance analytic = filter.process_noise(dt);
  const int panels = 200000;
  double xx = 0.0, xv = 0.0, vv = 0.0;
  for (int i = 0; i < panels; ++i) {
    const double r = (i + 0.5) * dt / panels;
    const double decay = std::exp(-(dt - r) / tau);
    const double ax = tau * (1.0 - decay);
    xx += ax * ax;
    xv += ax * decay;
    vv += decay * decay;
  }
  const double w = q * dt / panels;
  CHECK(analytic(0, 0) == Approx(w * xx).epsilon(1e-8));
  CHECK(analytic(0, 1) == Approx(w * xv).epsilon(1e-8));
  CHECK(analytic(1, 1) == Approx(w * vv).epsilon(1e-8));
  CHECK(analytic(2, 2) == analytic(0, 0));
  CHECK(analytic(0, 2) == 0.0);

  // tau >> dt: constant velocity's q [dt^3/3, dt^2/2, dt], on both sides of the series' switch
  for (const double long_tau : {1.0, 100.0, 1e6}) {
    const RelaxationFilter slow(white_noise(q), long_tau, 1.1, camera(1e-4));
    const Covariance c = slow.process_noise(dt);
    const double h = dt / long_tau;
    CHECK(c(0, 0) == Approx(q * dt * dt * dt / 3.0).epsilon(h + 1e-12));
    CHECK(c(0, 1) == Approx(q * dt * dt / 2.0).epsilon(h + 1e-12));
    CHECK(c(1, 1) == Approx(q * dt).epsilon(h + 1e-12));
  }
  // the series and the closed form agree where they meet (dt / tau = 1e-2)
  const RelaxationFilter below(white_noise(q), dt / 0.0099999, 1.1, camera(1e-4));
  const RelaxationFilter above(white_noise(q), dt / 0.0100001, 1.1, camera(1e-4));
  CHECK(below.process_noise(dt)(0, 0) == Approx(above.process_noise(dt)(0, 0)).epsilon(1e-5));
}

TEST_CASE("the covariance stays symmetric positive definite, and bad input is refused", "[relaxation]") {
  const RelaxationFilter filter(white_noise(0.01), 0.1, 1.1, camera(1e-9));
  Estimate e;
  e.mean << -0.1, 1.1, 0.0, 0.0;
  e.covariance.diagonal() << 1.0, 1e4, 1.0, 1e4;
  FilterState s = filter.start(e);
  for (int k = 1; k <= 500; ++k) {
    const double dt = k % 2 ? 1e-6 : 0.02;
    const FilterState predicted = filter.predict(s, dt);
    s = filter.update(predicted, filter.innovation(predicted), Position(1.1 * 0.01 * k, 0.0));
    REQUIRE(s.estimate.covariance == s.estimate.covariance.transpose());
    REQUIRE(s.estimate.covariance.llt().info() == Eigen::Success);
  }
  for (const double dt : {0.0, -0.005, std::nan(""), HUGE_VAL}) CHECK_THROWS_AS(filter.predict(s, dt), std::invalid_argument);
  CHECK_THROWS_WITH(RelaxationFilter(white_noise(0.01), 0.0, 1.1, camera(1e-4)), Catch::Contains("relaxation time"));
  CHECK_THROWS_WITH(RelaxationFilter(white_noise(0.01), 0.1, -1.0, camera(1e-4)), Catch::Contains("belt speed"));
  CHECK_THROWS_AS(RelaxationFilter(white_noise(-1.0), 0.1, 1.1, camera(1e-4)), std::invalid_argument);
  FilterState broken = s;
  broken.estimate.mean(1) = std::nan("");
  CHECK_THROWS_WITH(filter.predict(broken, 0.005), Catch::Contains("not finite"));
}

TEST_CASE("the ride to the belt end follows the relaxation to where it reaches the end", "[relaxation]") {
  for (const double vx0 : {0.6, 1.1, 1.6}) {  // slower than the belt, riding with it, faster
    Landing body;
    body.vx0 = vx0;
    const RelaxationFilter filter(white_noise(0.01), body.tau, body.u, camera(1e-4));
    const ExitState at = filter.ride_to_belt_end(ExitState{0.0, body.x0, body.y0, body.vx0, body.vy0}, 0.0);
    CHECK(at.x == 0.0);
    CHECK(body.x(at.t) == Approx(0.0).margin(1e-14));
    CHECK(at.y == Approx(body.y(at.t)).margin(1e-14));
    CHECK(at.vx == Approx(body.vx(at.t)).epsilon(1e-12));
    CHECK(at.vy == Approx(body.vy(at.t)).margin(1e-15));
  }
  const RelaxationFilter filter(white_noise(0.01), 0.05, 1.1, camera(1e-4));
  // beyond the end, not moving downstream or not finite: the state as it is, for the flight's checks
  const ExitState beyond{0.3, 0.01, 0.0, 1.0, 0.0};
  CHECK(filter.ride_to_belt_end(beyond, 0.0).t == 0.3);
  CHECK(filter.ride_to_belt_end(ExitState{0.3, -0.01, 0.0, -0.2, 0.0}, 0.0).x == -0.01);
  CHECK(filter.ride_to_belt_end(ExitState{0.3, -0.01, 0.0, std::nan(""), 0.0}, 0.0).x == -0.01);
}
