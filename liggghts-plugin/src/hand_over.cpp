// SPDX-License-Identifier: GPL-3.0-or-later
#include "hand_over.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <unordered_set>

namespace LAMMPS_NS {

namespace {

struct Box {
  double lo[3], hi[3];
};

Box bounding_box(const HandOverBody &body) {
  Box box{{1e300, 1e300, 1e300}, {-1e300, -1e300, -1e300}};
  for (const HandOverSphere &s : body.spheres)
    for (int k = 0; k < 3; ++k) {
      box.lo[k] = std::min(box.lo[k], s.x[k] - s.r);
      box.hi[k] = std::max(box.hi[k], s.x[k] + s.r);
    }
  return box;
}

bool boxes_overlap(const Box &a, const Box &b) {
  for (int k = 0; k < 3; ++k)
    if (a.hi[k] < b.lo[k] || b.hi[k] < a.lo[k]) return false;
  return true;
}

bool spheres_touch(const HandOverSphere &a, const HandOverSphere &b) {
  const double dx = a.x[0] - b.x[0], dy = a.x[1] - b.x[1], dz = a.x[2] - b.x[2];
  const double reach = a.r + b.r;
  return dx * dx + dy * dy + dz * dz < reach * reach;
}

bool touch(const HandOverBody &a, const Box &box_a, const HandOverBody &b, const Box &box_b) {
  if (!boxes_overlap(box_a, box_b)) return false;
  for (const HandOverSphere &sa : a.spheres)
    for (const HandOverSphere &sb : b.spheres)
      if (spheres_touch(sa, sb)) return true;
  return false;
}

bool due(const HandOverBody &body) { return !body.departed && body.past_plane; }

}  // namespace

bool bodies_touch(const HandOverBody &a, const HandOverBody &b) {
  return touch(a, bounding_box(a), b, bounding_box(b));
}

HandOverResult hand_over(const std::vector<HandOverBody> &bodies) {
  const std::size_t n = bodies.size();
  std::vector<Box> boxes(n);
  for (std::size_t i = 0; i < n; ++i) boxes[i] = bounding_box(bodies[i]);
  // Contacts between bodies of which one has not departed or has departed provisionally: the
  // only ones that decide anything.
  const auto settled = [&](std::size_t k) { return bodies[k].departed && !bodies[k].provisional; };
  std::vector<std::pair<std::size_t, std::size_t>> contacts;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      if (settled(i) && settled(j)) continue;
      if (touch(bodies[i], boxes[i], bodies[j], boxes[j])) contacts.emplace_back(i, j);
    }

  // Start from every due body going; drop one that touches a body that stays, until none does.
  std::vector<bool> going(n);
  for (std::size_t i = 0; i < n; ++i) going[i] = due(bodies[i]);
  const auto stays = [&](std::size_t k) { return !bodies[k].departed && !going[k]; };
  for (bool changed = true; changed;) {
    changed = false;
    for (const auto &[i, j] : contacts)
      for (const auto &[a, b] : {std::pair{i, j}, std::pair{j, i}})
        if (going[a] && !bodies[a].must_go && stays(b)) {
          going[a] = false;
          changed = true;
        }
  }

  HandOverResult result;
  for (std::size_t i = 0; i < n; ++i) {
    if (going[i]) result.depart.push_back(bodies[i].tag);
    else if (due(bodies[i])) result.held.push_back(bodies[i].tag);
  }
  for (const auto &[i, j] : contacts) {
    for (const auto &[a, b] : {std::pair{i, j}, std::pair{j, i}})
      if ((bodies[a].departed || going[a]) && stays(b)) result.late_contacts.emplace_back(bodies[a].tag, bodies[b].tag);
    if (!stays(i) && !stays(j) && (going[i] || going[j] || bodies[i].provisional || bodies[j].provisional))
      result.flight_contacts.emplace_back(bodies[i].tag, bodies[j].tag);
  }
  return result;
}

void append_hand_over_body(const HandOverBody &body, std::vector<double> &rows) {
  rows.insert(rows.end(), {static_cast<double>(body.tag), body.departed ? 1.0 : 0.0, body.past_plane ? 1.0 : 0.0,
                           body.must_go ? 1.0 : 0.0, body.provisional ? 1.0 : 0.0,
                           static_cast<double>(body.spheres.size())});
  for (const HandOverSphere &s : body.spheres) rows.insert(rows.end(), {s.x[0], s.x[1], s.x[2], s.r});
}

std::vector<HandOverBody> read_hand_over_bodies(const std::vector<double> &rows) {
  constexpr std::size_t kHead = 6, kSphere = 4;
  std::vector<HandOverBody> bodies;
  std::unordered_set<long> tags;
  for (std::size_t at = 0; at < rows.size();) {
    if (rows.size() - at < kHead) throw std::invalid_argument("hand-over rows: a body's head is cut off");
    const double count = rows[at + 5];
    if (!(count >= 0.0) || count != std::floor(count) || static_cast<double>((rows.size() - at - kHead) / kSphere) < count)
      throw std::invalid_argument("hand-over rows: a body's sphere count does not fit the rows");
    HandOverBody body{static_cast<long>(rows[at]), rows[at + 1] != 0.0, rows[at + 2] != 0.0, rows[at + 3] != 0.0,
                      rows[at + 4] != 0.0, {}};
    if (!tags.insert(body.tag).second) throw std::invalid_argument("hand-over rows: body " + std::to_string(body.tag) + " twice");
    at += kHead;
    body.spheres.resize(static_cast<std::size_t>(count));
    for (HandOverSphere &s : body.spheres) {
      s = HandOverSphere{{rows[at], rows[at + 1], rows[at + 2]}, rows[at + 3]};
      at += kSphere;
    }
    bodies.push_back(std::move(body));
  }
  return bodies;
}

}  // namespace LAMMPS_NS
