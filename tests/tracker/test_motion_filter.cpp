// SPDX-License-Identifier: GPL-3.0-or-later
// The motion-model interface: names, the factory, and constant velocity behind it unchanged.
#include <cmath>

#include <catch2/catch.hpp>

#include "sorter/tracking/imm_filter.h"
#include "sorter/tracking/motion_filter.h"
#include "sorter/tracking/relaxation_filter.h"

using namespace sorter::tracking;

TEST_CASE("motion models by name, and the factory builds the one named", "[motion]") {
  CHECK(motion_model_from_name("cv") == MotionModelKind::constant_velocity);
  CHECK(motion_model_from_name("imm") == MotionModelKind::interacting_multiple_model);
  CHECK(std::string(motion_model_name(MotionModelKind::constant_velocity)) == "cv");
  CHECK(std::string(motion_model_name(MotionModelKind::interacting_multiple_model)) == "imm");
  CHECK(motion_model_from_name("relaxation") == MotionModelKind::belt_relaxation);
  CHECK(std::string(motion_model_name(MotionModelKind::belt_relaxation)) == "relaxation");
  CHECK_THROWS_WITH(motion_model_from_name("CV"), Catch::Contains("expected cv, imm or relaxation"));
  CHECK_THROWS_WITH(motion_model_from_name(""), Catch::Contains("unknown motion model ''"));

  MotionFilterParameters p;
  p.kind = MotionModelKind::constant_velocity;
  CHECK(dynamic_cast<ConstantVelocityFilter*>(make_motion_filter(p, 1.1).get()) != nullptr);
  p.kind = MotionModelKind::interacting_multiple_model;
  CHECK(dynamic_cast<InteractingMultipleModelFilter*>(make_motion_filter(p, 1.1).get()) != nullptr);
  p.kind = MotionModelKind::belt_relaxation;
  CHECK(dynamic_cast<RelaxationFilter*>(make_motion_filter(p, 1.1).get()) != nullptr);
  CHECK_THROWS_WITH(make_motion_filter(p, std::nan("")), Catch::Contains("belt speed"));
}

TEST_CASE("constant velocity behind the interface is the Kalman filter", "[motion]") {
  ConstantVelocityModel model;
  model.acceleration_density_x = 0.3;
  model.acceleration_density_y = 0.1;
  PositionMeasurementModel camera;
  camera.sigma = 2e-4;
  ConstantVelocityFilter filter(model, camera);
  const KalmanFilter kf(model, camera);
  Estimate e;
  e.mean << -0.1, 1.1, 0.01, 0.0;
  e.covariance = Covariance::Identity() * 1e-4;
  FilterState s = filter.start(e);
  for (int k = 1; k <= 10; ++k) {
    const Position z(-0.1 + 0.0052 * k, 0.01 + 1e-4 * k);
    const FilterState predicted = filter.predict(s, 0.005);
    s = filter.update(predicted, filter.innovation(predicted), z);
    e = kf.update(kf.predict(e, 0.005), z);
    CHECK(s.estimate.mean == e.mean);
    CHECK(s.estimate.covariance == e.covariance);
  }
  filter.set_measurement_sigma(5e-4);
  CHECK(filter.measurement_sigma() == 5e-4);
  CHECK_THROWS_AS(filter.set_measurement_sigma(0.0), std::invalid_argument);
  CHECK(filter.measurement_sigma() == 5e-4);  // a refused value changes nothing
}
