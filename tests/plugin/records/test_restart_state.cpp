// SPDX-License-Identifier: GPL-3.0-or-later
// The states that the record fixes keep in restart files: what is written is read back, and a
// damaged state is refused with a reason instead of being read past its end.
#include <catch2/catch.hpp>

#include "restart_state.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <set>
#include <unordered_set>
#include <utility>
#include <vector>

using namespace LAMMPS_NS;

namespace {

std::vector<char> sample_state() {
  StateWriter state("sorter/test", 3);
  state.put(std::int64_t{-42});
  state.put(0.1);
  state.put(std::string("results/base/1/crossings.csv"));
  state.put(std::vector<double>{1.5, -2.25, 1e-300});
  state.put_integers(std::set<long>{7, 3, 11});
  state.put_pairs(std::map<long, long>{{5, 500}, {9, 900}});
  return state.bytes();
}

std::string refusal(const std::vector<char> &bytes, const std::string &style = "sorter/test", std::int64_t version = 3) {
  try {
    StateReader reader(bytes.data(), style, version);
    reader.integer();
    reader.real();
    reader.text();
    reader.reals();
    reader.integers<std::set<long>>();
    reader.pairs<std::map<long, long>>();
    reader.finish();
  } catch (const DamagedState &damage) {
    return damage.what;
  }
  return "";
}

void set_length(std::vector<char> &bytes, std::int64_t length) { std::memcpy(bytes.data(), &length, sizeof length); }

}  // namespace

TEST_CASE("A state reads back what was written, in order", "[restart]") {
  const std::vector<char> bytes = sample_state();
  std::int64_t length = 0;
  std::memcpy(&length, bytes.data(), sizeof length);
  CHECK(length == static_cast<std::int64_t>(bytes.size()));

  StateReader reader(bytes.data(), "sorter/test", 3);
  CHECK(reader.integer() == -42);
  CHECK(reader.real() == 0.1);
  CHECK(reader.text() == "results/base/1/crossings.csv");
  CHECK(reader.reals() == std::vector<double>{1.5, -2.25, 1e-300});
  CHECK(reader.integers<std::unordered_set<long>>() == std::unordered_set<long>{3, 7, 11});
  CHECK(reader.pairs<std::map<long, long>>() == std::map<long, long>{{5, 500}, {9, 900}});
  CHECK_NOTHROW(reader.finish());
}

TEST_CASE("A state of another style, version or layout is refused", "[restart]") {
  const std::vector<char> bytes = sample_state();
  CHECK(refusal(bytes) == "");
  CHECK_THAT(refusal(bytes, "sorter/other"), Catch::Contains("state of sorter/test, not of sorter/other"));
  CHECK_THAT(refusal(bytes, "sorter/test", 4), Catch::Contains("version 3; this build reads version 4"));

  StateReader reader(bytes.data(), "sorter/test", 3);
  reader.integer();
  try {
    reader.finish();
    FAIL("a state with unread bytes was accepted");
  } catch (const DamagedState &damage) {
    CHECK_THAT(damage.what, Catch::Contains("left unread"));
  }
}

TEST_CASE("A state cut short or with a wrong length is refused, never read past", "[restart]") {
  std::vector<char> bytes = sample_state();
  const std::int64_t full = static_cast<std::int64_t>(bytes.size());
  for (const std::int64_t cut : {full - 1, full - 8, full / 2, std::int64_t{40}}) {
    std::vector<char> shorter(bytes.begin(), bytes.begin() + cut);
    set_length(shorter, cut);
    CAPTURE(cut);
    CHECK_THAT(refusal(shorter), Catch::Contains("ends within") || Catch::Contains("exceeds") ||
                                     Catch::Contains("left unread") || Catch::Contains("not of"));
  }
  set_length(bytes, 3);
  CHECK_THAT(refusal(bytes), Catch::Contains("is not that of a state"));
  set_length(bytes, std::int64_t{1} << 50);
  CHECK_THAT(refusal(bytes), Catch::Contains("is not that of a state"));
}

TEST_CASE("A count beyond what the state holds is refused before anything is allocated", "[restart]") {
  StateWriter state("sorter/test", 1);
  state.put(std::numeric_limits<std::int64_t>::max());  // as a vector's size: 2^63 - 1 numbers
  std::vector<char> bytes = state.bytes();
  StateReader reader(bytes.data(), "sorter/test", 1);
  try {
    reader.reals();
    FAIL("a count of 2^63 - 1 was accepted");
  } catch (const DamagedState &damage) {
    CHECK_THAT(damage.what, Catch::Contains("exceeds what the rest of the state holds"));
  }
}

TEST_CASE("Non-finite numbers are refused, NaN only where a record means an event that did not happen", "[restart]") {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  StateWriter state("sorter/test", 1);
  state.put(std::vector<double>{1.0, nan});
  state.put(std::vector<double>{1.0, nan});
  state.put(std::vector<double>{inf});
  state.put(nan);
  const std::vector<char> bytes = state.bytes();
  StateReader reader(bytes.data(), "sorter/test", 1);
  const std::vector<double> sparse = reader.sparse_reals();
  REQUIRE(sparse.size() == 2);
  CHECK(std::isnan(sparse[1]));
  CHECK_THROWS_AS(reader.reals(), DamagedState);

  StateReader again(bytes.data(), "sorter/test", 1);
  again.sparse_reals();
  again.sparse_reals();
  CHECK_THROWS_AS(again.sparse_reals(), DamagedState);  // an infinity is never a record's value
  CHECK_THROWS_AS(again.real(), DamagedState);
}
