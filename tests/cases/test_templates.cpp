// SPDX-License-Identifier: GPL-3.0-or-later
// Checks the generated multi-sphere templates against Table 1 of the paper and their
// recorded shape factors against independent Monte Carlo estimates. It reads exactly what
// LIGGGHTS reads (templates.liggghts and the sphere files), not the generator's output
// tables, except for the shape-factor columns it verifies.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <fstream>
#include <map>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace {

const std::string kCaseDir = SORTER_SOURCE_DIR "/cases/sorter";
constexpr double kPi = 3.14159265358979323846;

struct Sphere {
  double x, y, z, r;
};
using Clump = std::vector<Sphere>;

struct Template {
  std::string id;
  int atom_type = 0;
  double density = 0.0;
  int nspheres = 0;
  std::string shape_file;
  double scale = 1.0;
  int clumptype = 0;
  double weight = 0.0;
};

// Table 1 of Pieper et al. (2018): average mass [kg] and density [kg/m3].
struct Table1Row {
  double mass, density;
};
const std::map<std::string, Table1Row> kTable1 = {
    {"peppercorns", {0.0272e-3, 551.47}},
    {"maize", {0.2624e-3, 1212.12}},
    {"coffee", {0.0915e-3, 1041.67}},
};

Clump read_clump(const std::string& path) {
  std::ifstream in(path);
  REQUIRE(in.good());
  Clump c;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    Sphere sp{};
    s >> sp.x >> sp.y >> sp.z >> sp.r;
    REQUIRE(!s.fail());
    c.push_back(sp);
  }
  return c;
}

std::vector<Template> read_templates(const std::string& material) {
  std::ifstream in(kCaseDir + "/templates/" + material + "/templates.liggghts");
  REQUIRE(in.good());
  const std::regex tpl(
      R"(^fix (\S+) all particletemplate/multisphere \d+ atom_type (\d+) density constant (\S+) nspheres (\d+) ntry \S+ spheres file \$\{case_dir\}/(\S+) scale (\S+) type (\d+)$)");
  std::vector<Template> out;
  std::map<std::string, double> weights;
  std::string line;
  while (std::getline(in, line)) {
    std::smatch m;
    if (std::regex_match(line, m, tpl)) {
      Template t;
      t.id = m[1];
      t.atom_type = std::stoi(m[2]);
      t.density = std::stod(m[3]);
      t.nspheres = std::stoi(m[4]);
      t.shape_file = kCaseDir + "/" + m[5].str();
      t.scale = std::stod(m[6]);
      t.clumptype = std::stoi(m[7]);
      out.push_back(t);
    } else if (line.rfind("fix batch_distribution", 0) == 0) {
      std::istringstream s(line);
      std::string word;
      std::vector<std::string> words;
      while (s >> word) words.push_back(word);
      REQUIRE(words.size() > 6);
      const int n = std::stoi(words[5]);
      REQUIRE(words.size() == static_cast<size_t>(6 + 2 * n));
      for (int i = 0; i < n; ++i) weights[words[6 + 2 * i]] = std::stod(words[7 + 2 * i]);
    }
  }
  for (auto& t : out) {
    REQUIRE(weights.count(t.id) == 1);
    t.weight = weights[t.id];
  }
  return out;
}

bool inside(const Clump& c, double x, double y, double z) {
  for (const auto& s : c)
    if ((x - s.x) * (x - s.x) + (y - s.y) * (y - s.y) + (z - s.z) * (z - s.z) <= s.r * s.r) return true;
  return false;
}

std::array<double, 6> bounds(const Clump& c) {
  std::array<double, 6> b{1e9, -1e9, 1e9, -1e9, 1e9, -1e9};
  for (const auto& s : c) {
    b[0] = std::min(b[0], s.x - s.r);
    b[1] = std::max(b[1], s.x + s.r);
    b[2] = std::min(b[2], s.y - s.r);
    b[3] = std::max(b[3], s.y + s.r);
    b[4] = std::min(b[4], s.z - s.r);
    b[5] = std::max(b[5], s.z + s.r);
  }
  return b;
}

// Hit-or-miss Monte Carlo in the bounding box.
double mc_volume(const Clump& c, int samples, std::mt19937_64& rng) {
  const auto b = bounds(c);
  std::uniform_real_distribution<double> ux(b[0], b[1]), uy(b[2], b[3]), uz(b[4], b[5]);
  int hits = 0;
  for (int i = 0; i < samples; ++i)
    if (inside(c, ux(rng), uy(rng), uz(rng))) ++hits;
  return (b[1] - b[0]) * (b[3] - b[2]) * (b[5] - b[4]) * hits / samples;
}

// Random points on each sphere; the exposed fraction lies in no other sphere.
double mc_surface(const Clump& c, int samples_per_sphere, std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  double area = 0.0;
  for (size_t i = 0; i < c.size(); ++i) {
    int exposed = 0;
    for (int k = 0; k < samples_per_sphere; ++k) {
      double dx = g(rng), dy = g(rng), dz = g(rng);
      const double n = std::sqrt(dx * dx + dy * dy + dz * dz);
      const double x = c[i].x + c[i].r * dx / n, y = c[i].y + c[i].r * dy / n, z = c[i].z + c[i].r * dz / n;
      bool covered = false;
      for (size_t j = 0; j < c.size() && !covered; ++j)
        if (j != i && (x - c[j].x) * (x - c[j].x) + (y - c[j].y) * (y - c[j].y) + (z - c[j].z) * (z - c[j].z) <
                          c[j].r * c[j].r)
          covered = true;
      if (!covered) ++exposed;
    }
    area += 4.0 * kPi * c[i].r * c[i].r * exposed / samples_per_sphere;
  }
  return area;
}

// Shadow area on the plane normal to unit vector d: Monte Carlo over the shadow's square.
double mc_projection(const Clump& c, std::array<double, 3> d, int samples, std::mt19937_64& rng) {
  std::array<double, 3> h = std::abs(d[0]) < 0.9 ? std::array<double, 3>{1, 0, 0} : std::array<double, 3>{0, 1, 0};
  auto cross = [](std::array<double, 3> a, std::array<double, 3> b) {
    return std::array<double, 3>{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  };
  auto e1 = cross(d, h);
  const double n1 = std::sqrt(e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2]);
  for (auto& v : e1) v /= n1;
  const auto e2 = cross(d, e1);
  std::vector<std::array<double, 3>> disc;
  double lo = 1e9, hi = -1e9;
  for (const auto& s : c) {
    const double a = s.x * e1[0] + s.y * e1[1] + s.z * e1[2], b = s.x * e2[0] + s.y * e2[1] + s.z * e2[2];
    disc.push_back({a, b, s.r});
    lo = std::min({lo, a - s.r, b - s.r});
    hi = std::max({hi, a + s.r, b + s.r});
  }
  std::uniform_real_distribution<double> u(lo, hi);
  int hits = 0;
  for (int i = 0; i < samples; ++i) {
    const double a = u(rng), b = u(rng);
    for (const auto& q : disc)
      if ((a - q[0]) * (a - q[0]) + (b - q[1]) * (b - q[1]) <= q[2] * q[2]) {
        ++hits;
        break;
      }
  }
  return (hi - lo) * (hi - lo) * hits / samples;
}

std::vector<std::map<std::string, std::string>> read_csv(const std::string& path) {
  std::ifstream in(path);
  REQUIRE(in.good());
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  {
    std::istringstream s(line);
    std::string f;
    while (std::getline(s, f, ',')) header.push_back(f);
  }
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string f;
    std::map<std::string, std::string> row;
    for (size_t i = 0; i < header.size() && std::getline(s, f, ','); ++i) row[header[i]] = f;
    rows.push_back(row);
  }
  return rows;
}

}  // namespace

TEST_CASE("Monte Carlo estimators reproduce two overlapping spheres analytically", "[cases][templates]") {
  // Two spheres of radius r whose centres are d apart along x.
  const double r = 1.0, d = 1.2, h = r - d / 2;
  const Clump c{{-d / 2, 0, 0, r}, {d / 2, 0, 0, r}};
  const double volume = 2 * 4.0 / 3 * kPi * r * r * r - kPi * (4 * r + d) * (2 * r - d) * (2 * r - d) / 12;
  const double surface = 2 * (4 * kPi * r * r - 2 * kPi * r * h);
  const double shadow_z = 2 * kPi * r * r - (2 * r * r * std::acos(d / (2 * r)) - d / 2 * std::sqrt(4 * r * r - d * d));
  std::mt19937_64 rng(42);
  CHECK(mc_volume(c, 400000, rng) == Approx(volume).epsilon(0.01));
  CHECK(mc_surface(c, 100000, rng) == Approx(surface).epsilon(0.01));
  CHECK(mc_projection(c, {0, 0, 1}, 400000, rng) == Approx(shadow_z).epsilon(0.01));
  CHECK(mc_projection(c, {1, 0, 0}, 400000, rng) == Approx(kPi * r * r).epsilon(0.01));
}

TEST_CASE("templates match Table 1 and the batch definition", "[cases][templates]") {
  std::mt19937_64 rng(20180601);
  for (const auto& [material, table] : kTable1) {
    INFO("material " << material);
    const auto templates = read_templates(material);
    // Five shape types x five sizes, each in blue and red.
    REQUIRE(templates.size() == 50);
    std::map<std::string, double> volume_of_shape;
    double inverse_mean = 0.0, weight_sum = 0.0, blue_weight = 0.0;
    for (const auto& t : templates) {
      INFO("template " << t.id);
      CHECK(t.density == Approx(table.density).epsilon(1e-9));
      CHECK((t.atom_type == 1 || t.atom_type == 2));
      const Clump c = read_clump(t.shape_file);
      CHECK(static_cast<int>(c.size()) == t.nspheres);
      CHECK(c.size() >= 8);
      CHECK(c.size() <= 10);
      if (!volume_of_shape.count(t.shape_file)) volume_of_shape[t.shape_file] = mc_volume(c, 400000, rng);
      const double mass = t.density * volume_of_shape[t.shape_file] * t.scale * t.scale * t.scale;
      inverse_mean += t.weight / mass;  // mass-based weights: number share ~ weight / mass
      weight_sum += t.weight;
      if (t.atom_type == 1) blue_weight += t.weight;
    }
    CHECK(weight_sum == Approx(1.0).epsilon(1e-4));
    CHECK(blue_weight == Approx(0.8).epsilon(1e-4));
    const double mean_mass = weight_sum / inverse_mean;
    CHECK(mean_mass == Approx(table.mass).epsilon(0.02));
    // Particle counts: 200 g of maize ~ 763, of coffee ~ 2186 (Pieper et al. 2018, section
    // 4.5); 50 g of peppercorns ~ 1840 (the paper gives none; the base case inserts 1838).
    const double batch = material == "peppercorns" ? 0.05 : 0.2;
    const double expected = material == "peppercorns" ? 1840 : material == "maize" ? 763 : 2186;
    CHECK(batch / mean_mass == Approx(expected).epsilon(0.02));
  }
}

TEST_CASE("recorded shape factors agree with independent estimates", "[cases][templates]") {
  std::mt19937_64 rng(7);
  for (const auto& [material, table] : kTable1) {
    const auto rows = read_csv(kCaseDir + "/templates/" + material + "/shape-factors.csv");
    REQUIRE(rows.size() == 50);
    for (const auto& row : rows) {
      if (row.at("colour") != "blue" || row.at("size_class") != "3") continue;  // one size per shape
      INFO(material << " shape " << row.at("shape"));
      const Clump c = read_clump(kCaseDir + "/templates/" + material + "/shape" + row.at("shape") + ".txt");
      const double volume = mc_volume(c, 400000, rng);
      const double d_v = std::cbrt(6.0 * volume / kPi);
      const double disc = kPi * d_v * d_v / 4;
      CHECK(std::stod(row.at("d_v_m")) == Approx(d_v).epsilon(0.01));
      CHECK(std::stod(row.at("sphericity")) == Approx(kPi * d_v * d_v / mc_surface(c, 40000, rng)).epsilon(0.02));
      CHECK(std::stod(row.at("phi_perp_x")) == Approx(disc / mc_projection(c, {1, 0, 0}, 200000, rng)).epsilon(0.02));
      CHECK(std::stod(row.at("phi_perp_z")) == Approx(disc / mc_projection(c, {0, 0, 1}, 200000, rng)).epsilon(0.02));
      // Orientation average over random directions (Marsaglia's uniform unit vectors).
      std::normal_distribution<double> g(0.0, 1.0);
      double shadow = 0.0;
      const int directions = 150;
      for (int k = 0; k < directions; ++k) {
        double a = g(rng), b = g(rng), e = g(rng);
        const double n = std::sqrt(a * a + b * b + e * e);
        shadow += mc_projection(c, {a / n, b / n, e / n}, 20000, rng) / directions;
      }
      CHECK(std::stod(row.at("phi_perp_mean")) == Approx(disc / shadow).epsilon(0.03));
      // A sphericity above 1 or a crosswise sphericity of 0 would break the drag law.
      CHECK(std::stod(row.at("sphericity")) <= 1.0);
      CHECK(std::stod(row.at("phi_perp_mean")) > 0.3);
    }
  }
}
