// SPDX-License-Identifier: GPL-3.0-or-later
#include "jet_field.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "sorter/exchange/text_format.h"

namespace sorter::jet {

namespace {

using sorter::exchange::LineReader;

double dot(const Vec3& u, const Vec3& v) { return u[0] * v[0] + u[1] * v[1] + u[2] * v[2]; }

Vec3 cross(const Vec3& u, const Vec3& v) {
  return {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open the jet field file: " + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw std::runtime_error(path + ": cannot read the jet field file");
  return text.str();
}

// Advances to the next line that is neither blank nor a comment; false at the end.
bool next_record(LineReader& reader) {
  while (reader.next()) {
    const auto& f = reader.fields();
    if (!f.empty() && f[0].front() != '#') return true;
  }
  return false;
}

void expect_record(LineReader& reader, std::string_view keyword, std::size_t values, const char* what) {
  const std::string expected = "'" + std::string(keyword) + "' followed by " + what;
  if (!next_record(reader)) {
    reader.fail("expected " + expected + ", found the end of the file");
  }
  const auto& f = reader.fields();
  if (f[0] != keyword) reader.fail("expected " + expected + " (header keywords in the order format, spacing, "
                                   "origin, size, cells), found '" + std::string(f[0]) + "'");
  if (f.size() != values + 1) reader.fail("expected " + expected);
}

// The shortest data line, "0 0 0 0 0 0", with the line end before it.
constexpr long kShortestDataLine = 12;
constexpr long kMaxBoxCubes = 10000000L;

// `text` is what `reader` reads: the header is checked against what follows it before anything
// is allocated for the data.
FieldGeometry parse_header(LineReader& reader, std::string_view text, const std::string& source) {
  FieldGeometry g;
  g.source = source;
  expect_record(reader, "format", 2, "'sorter-jet-field 1'");
  if (reader.fields()[1] != "sorter-jet-field") reader.fail("expected 'format sorter-jet-field 1': not a jet field file");
  if (reader.integer(reader.fields()[2], "the format version") != 1)
    reader.fail("unsupported jet field format version '" + std::string(reader.fields()[2]) + "' (this reader knows 1)");

  expect_record(reader, "spacing", 1, "the cube edge [m]");
  g.spacing = reader.finite_number(reader.fields()[1], "the cube edge [m]");
  if (!(g.spacing > 0.0)) reader.fail("expected a positive cube edge [m]");

  expect_record(reader, "origin", 3, "three coordinates [m]");
  for (int d = 0; d < 3; ++d) g.origin[d] = reader.finite_number(reader.fields()[d + 1], "a coordinate [m]");

  expect_record(reader, "size", 3, "three cube counts");
  for (int d = 0; d < 3; ++d) {
    const long n = reader.integer(reader.fields()[d + 1], "a cube count");
    if (n < 1 || n > 100000) reader.fail("expected cube counts between 1 and 100000");
    g.size[d] = static_cast<int>(n);
  }
  // The box is held whole in memory (25 bytes a cube): 1e7 cubes, 250 MB, is a 0.25 mm field of
  // the 2 mm export's box; a larger one is a mistake, not a finer field.
  const long capacity = static_cast<long>(g.size[0]) * g.size[1] * g.size[2];
  if (capacity > kMaxBoxCubes)
    reader.fail("the box of " + std::to_string(capacity) + " cubes is too large (at most " +
                std::to_string(kMaxBoxCubes) + ")");

  expect_record(reader, "cells", 1, "the number of data lines");
  g.cells = reader.integer(reader.fields()[1], "the number of data lines");
  // A field without a cube is still air everywhere: an empty export, not a jet.
  if (g.cells < 1 || g.cells > capacity)
    reader.fail("expected between 1 and " + std::to_string(capacity) + " data lines (the cubes of the box)");
  const auto header_end = static_cast<std::size_t>(reader.line().data() + reader.line().size() - text.data());
  const long rest = static_cast<long>(text.size() - header_end);
  if (g.cells > rest / kShortestDataLine)
    reader.fail("'cells " + std::to_string(g.cells) + "' announces more data lines than the file holds: only " +
                std::to_string(rest) + " bytes follow, room for at most " + std::to_string(rest / kShortestDataLine) +
                " (a data line takes at least " + std::to_string(kShortestDataLine) + " bytes, '0 0 0 0 0 0' and its line end)");
  return g;
}

}  // namespace

FieldGeometry JetField::read_geometry(const std::string& path) {
  // The header is at the top; reading the whole file stays simple and the data is small.
  const std::string text = read_text(path);
  LineReader reader(text, path);
  return parse_header(reader, text, path);
}

JetField JetField::read(const std::string& path) { return parse(read_text(path), path); }

JetField JetField::parse(std::string_view text, const std::string& source) {
  LineReader reader(text, source);
  JetField field;
  field.geometry_ = parse_header(reader, text, source);
  const auto& g = field.geometry_;
  const auto n = static_cast<std::size_t>(g.size[0]) * g.size[1] * g.size[2];
  field.velocity_.assign(n, Vec3{0.0, 0.0, 0.0});
  std::vector<unsigned char> seen(n, 0);

  long count = 0;
  while (reader.next()) {
    const auto& f = reader.fields();
    if (f.empty()) continue;
    if (f[0].front() == '#') reader.fail("comment lines are allowed only before the data lines");
    if (count == g.cells) reader.fail("expected the end of the data after " + std::to_string(g.cells) +
                                      " data lines ('cells " + std::to_string(g.cells) + "'), found more");
    if (f.size() != 6) reader.fail("expected a data line 'i j k ua ub us', found " + std::to_string(f.size()) + " fields");
    std::size_t index = 0;
    std::size_t stride = 1;
    static const char* const axis_names[] = {"i", "j", "k"};
    for (int d = 0; d < 3; ++d) {
      const long c = reader.integer(f[d], "a cube index");
      if (c < 0 || c >= g.size[d])
        reader.fail(std::string("cube index ") + axis_names[d] + " = " + std::to_string(c) + " lies outside the box (0 to " +
                    std::to_string(g.size[d] - 1) + ")");
      index += static_cast<std::size_t>(c) * stride;
      stride *= static_cast<std::size_t>(g.size[d]);
    }
    if (seen[index]) reader.fail("cube " + std::string(f[0]) + " " + std::string(f[1]) + " " + std::string(f[2]) + " is listed twice");
    seen[index] = 1;
    for (int d = 0; d < 3; ++d) field.velocity_[index][d] = reader.finite_number(f[3 + d], "a velocity component [m/s]");
    ++count;
  }
  if (count != g.cells) {
    reader.fail("expected " + std::to_string(g.cells) + " data lines ('cells " + std::to_string(g.cells) +
                "'), found " + std::to_string(count));
  }
  return field;
}

const Vec3* JetField::at(const Vec3& p) const noexcept {
  const auto& g = geometry_;
  std::size_t index = 0;
  std::size_t stride = 1;
  for (int d = 0; d < 3; ++d) {
    const double c = std::floor((p[d] - g.origin[d]) / g.spacing);
    if (!(c >= 0.0 && c < g.size[d])) return nullptr;
    index += static_cast<std::size_t>(c) * stride;
    stride *= static_cast<std::size_t>(g.size[d]);
  }
  return &velocity_[index];
}

JetBar::JetBar(FieldGeometry geometry, const BarPlacement& placement)
    : geometry_(std::move(geometry)), placement_(placement) {
  const auto unit = [](const Vec3& v) { return std::abs(dot(v, v) - 1.0) < 1e-9; };
  if (!unit(placement.axis)) throw std::invalid_argument("the bar axis must be a unit vector");
  if (!unit(placement.direction)) throw std::invalid_argument("the jet direction must be a unit vector");
  if (std::abs(dot(placement.axis, placement.direction)) > 1e-9)
    throw std::invalid_argument("the jet direction must be perpendicular to the bar axis");
  if (!(placement.pitch > 0.0)) throw std::invalid_argument("the valve pitch must be positive");
  if (placement.valves < 1) throw std::invalid_argument("the bar needs at least one valve");

  b_axis_ = cross(placement.direction, placement.axis);
  for (int d = 0; d < 3; ++d) origin0_[d] = placement.origin[d] + 0.5 * placement.pitch * placement.axis[d];

  // The union of the boxes is one box in the local frame, stretched along a by the bar.
  const auto& g = geometry_;
  const double h = g.spacing;
  const Vec3 lo{g.origin[0], g.origin[1], g.origin[2]};
  const Vec3 hi{g.origin[0] + g.size[0] * h + (placement.valves - 1) * placement.pitch, g.origin[1] + g.size[1] * h,
                g.origin[2] + g.size[2] * h};
  bounds_[0] = {HUGE_VAL, HUGE_VAL, HUGE_VAL};
  bounds_[1] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  for (int corner = 0; corner < 8; ++corner) {
    const Vec3 p{(corner & 1) ? hi[0] : lo[0], (corner & 2) ? hi[1] : lo[1], (corner & 4) ? hi[2] : lo[2]};
    for (int d = 0; d < 3; ++d) {
      const double x = origin0_[d] + p[0] * placement.axis[d] + p[1] * b_axis_[d] + p[2] * placement.direction[d];
      bounds_[0][d] = std::min(bounds_[0][d], x);
      bounds_[1][d] = std::max(bounds_[1][d], x);
    }
  }
}

void JetBar::set_field(JetField field) {
  const auto& g = field.geometry();
  if (g.spacing != geometry_.spacing || g.origin != geometry_.origin || g.size != geometry_.size)
    throw std::invalid_argument(g.source + ": the jet field's box changed since its header was read");
  field_ = std::move(field);
  has_field_ = true;
}

Vec3 JetBar::to_local(const Vec3& x) const noexcept {
  const Vec3 d{x[0] - origin0_[0], x[1] - origin0_[1], x[2] - origin0_[2]};
  return {dot(d, placement_.axis), dot(d, b_axis_), dot(d, placement_.direction)};
}

// Valves whose boxes may contain local coordinate a (valve 0's frame): valve v's box covers
// [a0 + v p, a0 + nx h + v p).
void JetBar::valve_range(double a, int& first, int& last) const noexcept {
  const double rel = a - geometry_.origin[0];
  const double width = geometry_.size[0] * geometry_.spacing;
  first = std::max(0, static_cast<int>(std::floor((rel - width) / placement_.pitch)));
  last = std::min(placement_.valves - 1, static_cast<int>(std::floor(rel / placement_.pitch)));
}

bool JetBar::inside_local(const Vec3& p) const noexcept {
  const auto& g = geometry_;
  const double h = g.spacing;
  if (!(p[1] >= g.origin[1] && p[1] < g.origin[1] + g.size[1] * h)) return false;
  if (!(p[2] >= g.origin[2] && p[2] < g.origin[2] + g.size[2] * h)) return false;
  int first = 0, last = -1;
  valve_range(p[0], first, last);
  for (int v = first; v <= last; ++v) {
    const double a = p[0] - v * placement_.pitch - g.origin[0];
    if (a >= 0.0 && a < g.size[0] * h) return true;
  }
  return false;
}

bool JetBar::inside(const Vec3& x) const noexcept { return inside_local(to_local(x)); }

Vec3 JetBar::velocity_local(const Vec3& p, const std::vector<unsigned char>& open) const {
  Vec3 u{0.0, 0.0, 0.0};
  if (!has_field_) return u;
  int first = 0, last = -1;
  valve_range(p[0], first, last);
  double largest = -1.0;
  for (int v = first; v <= last; ++v) {
    if (!open[static_cast<std::size_t>(v)]) continue;
    const Vec3* uv = field_.at({p[0] - v * placement_.pitch, p[1], p[2]});
    if (!uv) continue;
    if (placement_.overlap == Overlap::sum) {
      for (int d = 0; d < 3; ++d) u[d] += (*uv)[d];
    } else if (const double m = dot(*uv, *uv); m > largest) {
      largest = m;
      u = *uv;
    }
  }
  return u;
}

Vec3 JetBar::velocity(const Vec3& x, const std::vector<unsigned char>& open) const {
  const Vec3 ul = velocity_local(to_local(x), open);
  Vec3 u{};
  for (int d = 0; d < 3; ++d) u[d] = ul[0] * placement_.axis[d] + ul[1] * b_axis_[d] + ul[2] * placement_.direction[d];
  return u;
}

BodySample JetBar::sample_body(const std::vector<Sphere>& spheres, const Vec3& centre_of_mass,
                               const std::vector<unsigned char>& open) const {
  const auto& g = geometry_;
  const double h = g.spacing;
  auto& local = scratch_;  // sphere centre (local) and radius
  local.clear();
  Vec3 lo{HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi{-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  for (const auto& s : spheres) {
    const Vec3 c = to_local(s.centre);
    local.push_back({c[0], c[1], c[2], s.radius});
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], c[d] - s.radius);
      hi[d] = std::max(hi[d], c[d] + s.radius);
    }
  }
  BodySample sample;
  // No open valve reaches the body: still air. Then only whether it is in the field matters, and
  // a centre of mass inside a box settles that without visiting the cubes.
  int reach_first = 0, reach_last = -1, unused = 0;
  valve_range(lo[0], reach_first, unused);
  valve_range(hi[0], unused, reach_last);
  bool blowing = false;
  for (int v = std::max(reach_first - 1, 0); v <= std::min(reach_last + 1, placement_.valves - 1) && !blowing; ++v)
    blowing = open[static_cast<std::size_t>(v)] != 0;
  if (!blowing && inside_local(to_local(centre_of_mass))) {
    sample.in_field = true;
    return sample;
  }
  // Cube centres of the lattice: origin + (n + 1/2) h along each local axis.
  std::array<long, 3> first{}, last{};
  for (int d = 0; d < 3; ++d) {
    first[d] = static_cast<long>(std::ceil((lo[d] - g.origin[d]) / h - 0.5));
    last[d] = static_cast<long>(std::floor((hi[d] - g.origin[d]) / h - 0.5));
  }
  Vec3 sum{0.0, 0.0, 0.0};
  for (long k = first[2]; k <= last[2]; ++k) {
    for (long j = first[1]; j <= last[1]; ++j) {
      for (long i = first[0]; i <= last[0]; ++i) {
        const Vec3 p{g.origin[0] + (static_cast<double>(i) + 0.5) * h, g.origin[1] + (static_cast<double>(j) + 0.5) * h,
                     g.origin[2] + (static_cast<double>(k) + 0.5) * h};
        const bool in_body = std::any_of(local.begin(), local.end(), [&](const std::array<double, 4>& s) {
          const double dx = p[0] - s[0], dy = p[1] - s[1], dz = p[2] - s[2];
          return dx * dx + dy * dy + dz * dz <= s[3] * s[3];
        });
        if (!in_body || !inside_local(p)) continue;
        const Vec3 u = velocity_local(p, open);
        for (int d = 0; d < 3; ++d) sum[d] += u[d];
        ++sample.cells;
      }
    }
  }
  Vec3 ul{0.0, 0.0, 0.0};
  if (sample.cells > 0) {
    for (int d = 0; d < 3; ++d) ul[d] = sum[d] / sample.cells;
    sample.in_field = true;
  } else {
    const Vec3 c = to_local(centre_of_mass);
    if (!inside_local(c)) return sample;
    ul = velocity_local(c, open);
    sample.in_field = true;
  }
  for (int d = 0; d < 3; ++d)
    sample.velocity[d] = ul[0] * placement_.axis[d] + ul[1] * b_axis_[d] + ul[2] * placement_.direction[d];
  return sample;
}

}  // namespace sorter::jet
