// SPDX-License-Identifier: GPL-3.0-or-later
// The camera's centroid error against the normal distribution's own figures: moments, the
// share of draws beyond 2 SD, and no correlation between axes, frames or bodies; and what a
// draw depends on.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "centroid_error.h"

using sorter::camera::CentroidError;

namespace {

struct Sample {
  std::vector<double> x, y;
};

// Errors of bodies 1..bodies in frames 0..frames-1 of a 200 Hz camera, in that order (body fastest).
Sample draw(const CentroidError &error, int frames, int bodies) {
  Sample s;
  for (int k = 0; k < frames; ++k) {
    for (int b = 1; b <= bodies; ++b) {
      const auto d = error.offset(k / 200.0, b);
      s.x.push_back(d[0]);
      s.y.push_back(d[1]);
    }
  }
  return s;
}

double mean(const std::vector<double> &v) {
  double sum = 0.0;
  for (double x : v) sum += x;
  return sum / static_cast<double>(v.size());
}

// Pearson correlation of a[i] with b[i + lag].
double correlation(const std::vector<double> &a, const std::vector<double> &b, std::size_t lag) {
  const std::size_t n = a.size() - lag;
  double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
  for (std::size_t i = 0; i < n; ++i) {
    sa += a[i];
    sb += b[i + lag];
    saa += a[i] * a[i];
    sbb += b[i + lag] * b[i + lag];
    sab += a[i] * b[i + lag];
  }
  const double m = static_cast<double>(n);
  return (sab / m - sa / m * sb / m) / std::sqrt((saa / m - sa * sa / m / m) * (sbb / m - sb * sb / m / m));
}

}  // namespace

TEST_CASE("The centroid error has the normal distribution's moments on each axis", "[centroid_error]") {
  const double sd = 3.0e-4;
  const Sample s = draw(CentroidError(sd, 7), 400, 250);  // 100,000 detections
  const double n = static_cast<double>(s.x.size());
  for (const std::vector<double> *axis : {&s.x, &s.y}) {
    double second = 0, fourth = 0, beyond_two_sd = 0;
    for (double d : *axis) {
      second += d * d;
      fourth += d * d * d * d;
      if (std::abs(d) > 2.0 * sd) beyond_two_sd += 1;
    }
    // Standard errors at n = 1e5: mean sd/316, SD 0.22 %, kurtosis 0.8 %, tail share 0.066 %.
    CHECK(std::abs(mean(*axis)) < 4.0 * sd / std::sqrt(n));
    CHECK(std::sqrt(second / n) == Approx(sd).epsilon(0.01));
    CHECK(fourth / n / std::pow(second / n, 2) == Approx(3.0).epsilon(0.03));
    CHECK(beyond_two_sd / n == Approx(0.0455).margin(0.0027));  // 2 (1 - Phi(2)) = 0.04550
  }
}

TEST_CASE("The centroid errors of axes, frames and bodies are uncorrelated", "[centroid_error]") {
  const int bodies = 250;
  const Sample s = draw(CentroidError(1.0, 11), 400, bodies);
  const double bound = 4.0 / std::sqrt(static_cast<double>(s.x.size()));  // 4 standard errors of r
  CHECK(std::abs(correlation(s.x, s.y, 0)) < bound);       // the two axes of one detection
  CHECK(std::abs(correlation(s.x, s.x, 1)) < bound);       // neighbouring bodies in one frame
  CHECK(std::abs(correlation(s.y, s.y, bodies)) < bound);  // one body in consecutive frames
  CHECK(std::abs(correlation(s.x, s.y, bodies)) < bound);
}

TEST_CASE("A detection's error depends on seed, frame time and body alone", "[centroid_error]") {
  const CentroidError a(1.0e-3, 42);
  const CentroidError b(1.0e-3, 42);
  const double t = 2.85;
  CHECK(a.offset(t, 1234) == b.offset(t, 1234));
  CHECK(a.offset(t, 1234) == a.offset(t, 1234));
  CHECK(a.offset(t, 1234) != a.offset(t + 1.0e-9, 1234));
  CHECK(a.offset(t, 1234) != a.offset(t, 1235));
  CHECK(a.offset(t, 1234) != CentroidError(1.0e-3, 43).offset(t, 1234));
  // One instant reached by cameras of 100, 200 and 300 Hz (frame times t0 + k/f): one error.
  CHECK(a.offset(2.8 + 3 / 100.0, 7) == a.offset(2.8 + 6 / 200.0, 7));
  CHECK(a.offset(2.8 + 3 / 100.0, 7) == a.offset(2.8 + 9 / 300.0, 7));
  // The SD scales the same draw.
  const auto unit = CentroidError(1.0, 42).offset(t, 1234);
  CHECK(a.offset(t, 1234)[0] == Approx(1.0e-3 * unit[0]).epsilon(1e-12));
  CHECK(a.offset(t, 1234)[1] == Approx(1.0e-3 * unit[1]).epsilon(1e-12));
}

TEST_CASE("A zero SD gives exact centroids, a negative or non-finite SD is refused", "[centroid_error]") {
  CHECK(CentroidError(0.0, 1).offset(3.0, 4) == std::array<double, 2>{0.0, 0.0});
  CHECK_THROWS_AS(CentroidError(-1.0e-4, 1), std::invalid_argument);
  CHECK_THROWS_AS(CentroidError(std::numeric_limits<double>::quiet_NaN(), 1), std::invalid_argument);
  CHECK_THROWS_AS(CentroidError(std::numeric_limits<double>::infinity(), 1), std::invalid_argument);
}

TEST_CASE("Every draw is finite, the extreme inputs too, a time that is not is refused", "[centroid_error]") {
  const CentroidError error(1.0, 0);
  for (double time : {0.0, -1.0e-9, 9.0e9}) {
    for (std::int64_t body : {std::int64_t{0}, std::int64_t{1}, std::numeric_limits<std::int64_t>::min()}) {
      const auto d = error.offset(time, body);
      CHECK(std::isfinite(d[0]));
      CHECK(std::isfinite(d[1]));
      CHECK(std::hypot(d[0], d[1]) < 9.0);  // sqrt(-2 ln 2^-53) = 8.57: the largest radius there is
    }
  }
  CHECK_THROWS_AS(error.offset(std::numeric_limits<double>::quiet_NaN(), 1), std::invalid_argument);
  CHECK_THROWS_AS(error.offset(std::numeric_limits<double>::infinity(), 1), std::invalid_argument);
  CHECK_THROWS_AS(error.offset(1.0e10, 1), std::invalid_argument);
}
