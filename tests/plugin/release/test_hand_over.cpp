// SPDX-License-Identifier: GPL-3.0-or-later
// The hand-over rule of fix sorter/departures (hand_over.h): contacts by hand, and the decision
// against its graph form, computed independently: a due body departs exactly when every body
// connected to it through contacts among bodies not departed is due as well.
#include "hand_over.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <random>
#include <set>
#include <stdexcept>

using LAMMPS_NS::HandOverBody;
using LAMMPS_NS::HandOverSphere;

namespace {

HandOverBody body(long tag, bool departed, bool past_plane, std::vector<HandOverSphere> spheres, bool must_go = false,
                  bool provisional = false) {
  return HandOverBody{tag, departed, past_plane, must_go, provisional, std::move(spheres)};
}

HandOverSphere sphere(double x, double y, double z, double r) { return HandOverSphere{{x, y, z}, r}; }

std::set<long> as_set(const std::vector<long> &tags) { return {tags.begin(), tags.end()}; }

}  // namespace

TEST_CASE("spheres touch when their centres are nearer than the sum of their radii") {
  // 3-4-5 triangle (exact in binary): centres 5 apart, radii 2 and 3 just meet.
  const HandOverBody a = body(1, false, false, {sphere(0, 0, 0, 2)});
  CHECK_FALSE(LAMMPS_NS::bodies_touch(a, body(2, false, false, {sphere(3, 4, 0, 3)})));
  CHECK(LAMMPS_NS::bodies_touch(a, body(2, false, false, {sphere(3, 4, 0, 3.0001)})));
  // Overlapping bounding boxes, no sphere within reach: a rod of two spheres and one beside its middle,
  // 2.5 from either end sphere's centre against a reach of 1.5.
  const HandOverBody rod = body(3, false, false, {sphere(0, 0, 0, 1), sphere(4, 0, 0, 1)});
  CHECK_FALSE(LAMMPS_NS::bodies_touch(rod, body(4, false, false, {sphere(2, 1.5, 0, 0.5)})));
  CHECK(LAMMPS_NS::bodies_touch(rod, body(4, false, false, {sphere(4, 1.4, 0, 0.5)})));
}

TEST_CASE("a due body departs unless it touches a body that stays") {
  const auto at = [](double x) { return std::vector<HandOverSphere>{sphere(x, 0, 0, 0.5)}; };
  SECTION("alone") {
    const auto r = LAMMPS_NS::hand_over({body(1, false, true, at(0)), body(2, false, false, at(-5))});
    CHECK(r.depart == std::vector<long>{1});
    CHECK(r.held.empty());
    CHECK(r.late_contacts.empty());
  }
  SECTION("pushed by a body behind the plane: held back") {
    const auto r = LAMMPS_NS::hand_over({body(1, false, true, at(0)), body(2, false, false, at(-0.9))});
    CHECK(r.depart.empty());
    CHECK(r.held == std::vector<long>{1});
    CHECK(r.late_contacts.empty());
  }
  SECTION("two due bodies touching depart together") {
    const auto r = LAMMPS_NS::hand_over({body(1, false, true, at(0.9)), body(2, false, true, at(0))});
    CHECK(as_set(r.depart) == std::set<long>{1, 2});
  }
  SECTION("a chain is held by its last link behind the plane") {
    const auto r = LAMMPS_NS::hand_over(
        {body(1, false, true, at(1.8)), body(2, false, true, at(0.9)), body(3, false, false, at(0)), body(4, false, true, at(9))});
    CHECK(r.depart == std::vector<long>{4});
    CHECK(as_set(r.held) == std::set<long>{1, 2});
  }
  SECTION("a departed body touched by one behind the plane is a late contact") {
    const auto r = LAMMPS_NS::hand_over({body(1, true, true, at(0.9)), body(2, false, false, at(0))});
    CHECK(r.depart.empty());
    CHECK(r.late_contacts == std::vector<std::pair<long, long>>{{1, 2}});
  }
  SECTION("contacts among settled departed bodies decide nothing") {
    const auto r = LAMMPS_NS::hand_over({body(1, true, true, at(0.9)), body(2, true, true, at(0))});
    CHECK(r.late_contacts.empty());
    CHECK(r.flight_contacts.empty());
  }
  SECTION("a provisional body's contacts in flight are listed, with settled and with departing bodies") {
    const auto r = LAMMPS_NS::hand_over({body(1, true, true, at(0.9), false, true), body(2, true, true, at(0)),
                                         body(3, false, true, at(1.8)), body(4, false, true, at(9)),
                                         body(5, false, false, at(9.9))});
    CHECK(as_set(r.depart) == std::set<long>{3});
    CHECK(r.held == std::vector<long>{4});
    CHECK(std::set<std::pair<long, long>>(r.flight_contacts.begin(), r.flight_contacts.end()) ==
          std::set<std::pair<long, long>>{{1, 2}, {1, 3}});
    CHECK(r.late_contacts.empty());
  }
  SECTION("a provisional body caught by one behind the plane is a late contact") {
    const auto r = LAMMPS_NS::hand_over({body(1, true, true, at(0.9), false, true), body(2, false, false, at(0))});
    CHECK(r.late_contacts == std::vector<std::pair<long, long>>{{1, 2}});
    CHECK(r.flight_contacts.empty());
  }
  SECTION("held for as long as allowed: departs anyway, and the contact is late") {
    const auto r = LAMMPS_NS::hand_over({body(1, false, true, at(0), true), body(2, false, false, at(-0.9))});
    CHECK(r.depart == std::vector<long>{1});
    CHECK(r.late_contacts == std::vector<std::pair<long, long>>{{1, 2}});
  }
}

TEST_CASE("the decision is the contact graph's: due bodies depart by whole components") {
  std::mt19937 random(20261217);
  std::uniform_real_distribution<double> position(0.0, 6.0), radius(0.2, 0.8);
  std::bernoulli_distribution departed(0.2), past(0.6);
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<HandOverBody> bodies;
    const int n = 2 + trial % 12;
    for (int i = 0; i < n; ++i) {
      std::vector<HandOverSphere> spheres;
      for (int s = 0; s < 1 + i % 3; ++s) spheres.push_back(sphere(position(random), position(random) / 3, 0, radius(random)));
      bodies.push_back(body(100 + i, departed(random), past(random), spheres));
    }
    // Components among the bodies not departed, by depth-first search over brute-force contacts.
    std::vector<int> component(n, -1);
    for (int seed = 0; seed < n; ++seed) {
      if (bodies[seed].departed || component[seed] >= 0) continue;
      std::vector<int> stack{seed};
      component[seed] = seed;
      while (!stack.empty()) {
        const int i = stack.back();
        stack.pop_back();
        for (int j = 0; j < n; ++j)
          if (!bodies[j].departed && component[j] < 0 && LAMMPS_NS::bodies_touch(bodies[i], bodies[j])) {
            component[j] = seed;
            stack.push_back(j);
          }
      }
    }
    std::set<long> expected_depart, expected_held;
    std::set<std::pair<long, long>> expected_late;
    for (int i = 0; i < n; ++i) {
      if (bodies[i].departed || !bodies[i].past_plane) continue;
      bool whole = true;
      for (int j = 0; j < n; ++j) whole = whole && (component[j] != component[i] || bodies[j].past_plane);
      (whole ? expected_depart : expected_held).insert(bodies[i].tag);
    }
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const bool gone = bodies[i].departed || expected_depart.count(bodies[i].tag);
        const bool stays = !bodies[j].departed && !expected_depart.count(bodies[j].tag);
        if (i != j && gone && stays && LAMMPS_NS::bodies_touch(bodies[i], bodies[j]))
          expected_late.insert({bodies[i].tag, bodies[j].tag});
      }
    const auto r = LAMMPS_NS::hand_over(bodies);
    INFO("trial " << trial);
    CHECK(as_set(r.depart) == expected_depart);
    CHECK(as_set(r.held) == expected_held);
    CHECK(std::set<std::pair<long, long>>(r.late_contacts.begin(), r.late_contacts.end()) == expected_late);
    // A departed body touching one that stays is in the late contacts: none of a due body that departs.
    CHECK(std::none_of(r.late_contacts.begin(), r.late_contacts.end(), [&](const auto &p) {
      return !bodies[static_cast<std::size_t>(p.first - 100)].departed;
    }));
  }
}

TEST_CASE("the bodies survive their flat rows, and broken rows are refused") {
  const std::vector<HandOverBody> bodies{body(7, true, false, {sphere(1, 2, 3, 0.5), sphere(-1, 0, 0.25, 0.125)}, false, true),
                                         body(9, false, true, {}, true)};
  std::vector<double> rows;
  for (const HandOverBody &b : bodies) LAMMPS_NS::append_hand_over_body(b, rows);
  CHECK(rows.size() == 6 + 8 + 6);
  const auto back = LAMMPS_NS::read_hand_over_bodies(rows);
  REQUIRE(back.size() == 2);
  CHECK(back[0].tag == 7);
  CHECK(back[0].departed);
  CHECK_FALSE(back[0].past_plane);
  CHECK(back[0].provisional);
  CHECK_FALSE(back[1].provisional);
  REQUIRE(back[0].spheres.size() == 2);
  CHECK(back[0].spheres[1].x[2] == 0.25);
  CHECK(back[0].spheres[1].r == 0.125);
  CHECK(back[1].must_go);
  CHECK(back[1].spheres.empty());

  std::vector<double> cut(rows.begin(), rows.end() - 7);
  CHECK_THROWS_AS(LAMMPS_NS::read_hand_over_bodies(cut), std::invalid_argument);
  std::vector<double> twice = rows;
  twice.insert(twice.end(), rows.begin() + 14, rows.end());
  CHECK_THROWS_WITH(LAMMPS_NS::read_hand_over_bodies(twice), Catch::Contains("body 9 twice"));
  rows[5] = 2.5;
  CHECK_THROWS_AS(LAMMPS_NS::read_hand_over_bodies(rows), std::invalid_argument);
}
