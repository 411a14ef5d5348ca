// SPDX-License-Identifier: GPL-3.0-or-later
#include "sorter/tracking/options.h"

#include <algorithm>
#include <charconv>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "sorter/exchange/text_format.h"

namespace sorter::tracking {

namespace {

// The values a numeric option accepts: min <= v <= max, or min < v <= max when min is excluded.
// Every bound is finite, so the range also refuses NaN and infinity.
struct Range {
  double min;
  double max;
  bool min_excluded = false;

  bool contains(double v) const { return (min_excluded ? v > min : v >= min) && v <= max; }
  /// "0 < S <= 1" for the value name S.
  std::string text(const char* value_name) const {
    return exchange::short_number(min) + (min_excluded ? " < " : " <= ") + value_name + " <= " +
           exchange::short_number(max);
  }
};

// Bounds shared by many options. Lengths stay within the frames' coordinates (docs/protocol.md,
// 'Frame files'); speeds, costs and densities are bounded far beyond any sorter's so that every
// product the tracker forms stays finite.
constexpr double max_length = 1e6;  // m
constexpr double max_speed = 1e3;   // m/s
const Range any_length{-max_length, max_length};
const Range positive_speed{0.0, max_speed, true};
// A sigma below 1 nm would square to nothing against the coordinates; one above a valve's pitch
// cannot sort.
const Range measurement_sigma_range{1e-9, 0.01};

struct OptionSpec {
  const char* name;
  const char* value_name;  ///< nullptr: a flag without value
  std::optional<Range> range;
  std::function<std::string(const DaemonOptions&)> default_text;
  std::function<void(DaemonOptions&, const std::string& value)> apply;
  const char* help;
};

[[noreturn]] void refuse(const char* name, const char* value_name, const char* kind, const Range& range,
                         const std::string& value) {
  throw UsageError("option " + std::string(name) + " " + value_name + ": expected " + kind + " " +
                   range.text(value_name) + ", found '" + value + "'");
}

double parse_number(const char* name, const char* value_name, const Range& range, const std::string& value) {
  double result = 0.0;
  const char* first = value.data();
  const char* last = value.data() + value.size();
  if (first != last && *first == '+') ++first;
  const auto [end, error] = std::from_chars(first, last, result);
  if (value.empty() || error != std::errc() || end != last || !range.contains(result)) {
    refuse(name, value_name, "a finite number", range, value);
  }
  return result;
}

int parse_integer(const char* name, const char* value_name, const Range& range, const std::string& value) {
  int result = 0;
  const auto [end, error] = std::from_chars(value.data(), value.data() + value.size(), result);
  if (value.empty() || error != std::errc() || end != value.data() + value.size() || !range.contains(result)) {
    refuse(name, value_name, "an integer", range, value);
  }
  return result;
}

std::string number_text(double v) {
  std::ostringstream out;
  out.imbue(std::locale::classic());
  out << v;
  return out.str();
}

template <class Get>
auto number_option(const char* name, const char* value_name, Get get, Range range, const char* help) {
  return OptionSpec{name, value_name, range, [get](const DaemonOptions& o) { return number_text(get(o)); },
                    [=](DaemonOptions& o, const std::string& v) { get(o) = parse_number(name, value_name, range, v); },
                    help};
}

template <class Get>
auto integer_option(const char* name, const char* value_name, Get get, Range range, const char* help) {
  return OptionSpec{name, value_name, range, [get](const DaemonOptions& o) { return std::to_string(get(o)); },
                    [=](DaemonOptions& o, const std::string& v) { get(o) = parse_integer(name, value_name, range, v); },
                    help};
}

template <class Get>
auto path_option(const char* name, Get get, const char* help) {
  return OptionSpec{name, "FILE", std::nullopt, [](const DaemonOptions&) { return std::string("not written"); },
                    [get](DaemonOptions& o, const std::string& v) { get(o) = v; }, help};
}

const std::vector<OptionSpec>& option_table() {
  static const std::vector<OptionSpec> table = {
      // Geometry and valves (docs/protocol.md, 'Valves'; docs/separation.md).
      number_option("--bar-x", "M", [](auto& o) -> auto& { return o.tracker.flight.jets.x; }, any_length,
                    "x where the jets' axes meet the mean flight path, behind the belt end"),
      number_option("--aim-z", "M", [](auto& o) -> auto& { return o.tracker.flight.jets.z; }, any_length,
                    "height of the mean flight path at --bar-x (irrelevant for vertical jets)"),
      number_option("--jet-dir-x", "D", [](auto& o) -> auto& { return o.tracker.flight.jets.dir_x; },
                    Range{-1e6, 1e6}, "x component of the jets' direction (0: vertical jets, the plane x = --bar-x)"),
      number_option("--jet-dir-z", "D", [](auto& o) -> auto& { return o.tracker.flight.jets.dir_z; },
                    Range{0.0, 1e6, true}, "z component of the jets' direction (any length: only the angle counts)"),
      number_option("--belt-end-x", "M", [](auto& o) -> auto& { return o.tracker.flight.belt_end_x; }, any_length,
                    "x of the belt end, where the flight begins"),
      number_option("--release-z", "M", [](auto& o) -> auto& { return o.tracker.flight.release_z; }, any_length,
                    "height at which the mean flight path leaves the belt end"),
      number_option("--gravity", "G", [](auto& o) -> auto& { return o.tracker.flight.gravity; }, Range{0.0, 1e3},
                    "gravitational acceleration along -z during the flight [m/s^2]"),
      number_option("--window-x-max", "M", [](auto& o) -> auto& { return o.tracker.management.window_x_max; },
                    any_length, "downstream edge of the camera window; a missed track predicted beyond it has left"),
      // The nozzle bar's own limit (fix sorter/nozzlebar, keyword valves).
      integer_option("--nozzles", "N", [](auto& o) -> auto& { return o.tracker.bar.nozzles; }, Range{1, 100000},
                     "number of valves across the belt"),
      number_option("--y-min", "M", [](auto& o) -> auto& { return o.tracker.bar.y_min; }, any_length,
                    "left border of valve 0"),
      number_option("--y-max", "M", [](auto& o) -> auto& { return o.tracker.bar.y_max; }, any_length,
                    "right border of the last valve"),
      number_option("--duration", "S", [](auto& o) -> auto& { return o.tracker.valves.duration; },
                    Range{0.0, 1.0, true}, "valve activation duration d: open t - d/2 to t + d/2 (paper base case 5 ms)"),
      // The protocol's colour classes (docs/protocol.md, 'Frame, units and colour classes').
      integer_option("--eject-color", "C", [](auto& o) -> auto& { return o.tracker.valves.eject_color; },
                     Range{0, 255}, "colour class to eject (majority over the track's measurements)"),
      number_option("--neighbor-radius", "M", [](auto& o) -> auto& { return o.tracker.valves.neighbor_radius; },
                    Range{0.0, max_length},
                    "also open the neighbouring valve when the predicted y is within M of a valve border (0: off)"),
      // Filter.
      OptionSpec{"--measurement-sigma", "M", measurement_sigma_range,
                 [](const DaemonOptions& o) {
                   return o.tracker.estimate_measurement_noise ? std::string("auto")
                                                                : number_text(o.tracker.motion.measurement.sigma);
                 },
                 [](DaemonOptions& o, const std::string& v) {
                   o.tracker.estimate_measurement_noise = v == "auto";
                   if (v == "auto") {
                     o.tracker.motion.measurement.sigma = MeasurementNoiseParameters{}.prior_sigma;
                     return;
                   }
                   try {
                     o.tracker.motion.measurement.sigma = parse_number("--measurement-sigma", "M", measurement_sigma_range, v);
                   } catch (const UsageError&) {
                     refuse("--measurement-sigma", "M", "'auto' or a finite number", measurement_sigma_range, v);
                   }
                 },
                 "standard deviation of a measured centre per axis [m]: the camera's, when known; 'auto' estimates it "
                 "online from every confirmed track's successive measurements (starting from 0.0003)"},
      OptionSpec{"--motion-model", "NAME", std::nullopt,
                 [](const DaemonOptions& o) { return std::string(motion_model_name(o.tracker.motion.kind)); },
                 [](DaemonOptions& o, const std::string& v) {
                   try {
                     o.tracker.motion.kind = motion_model_from_name(v);
                   } catch (const std::invalid_argument&) {
                     throw UsageError("option --motion-model NAME: expected cv, imm or relaxation, found '" + v + "'");
                   }
                 },
                 "cv: constant velocity; imm: constant velocity mixed with a manoeuvring model; relaxation: the "
                 "velocity relaxing towards the belt's (--belt-speed) with --relaxation-time, on the belt up to its end "
                 "(docs/tracker.md)"},
      number_option("--accel-density-x", "Q", [](auto& o) -> auto& { return o.tracker.motion.steady.acceleration_density_x; },
                    Range{0.0, 1e6}, "white-noise acceleration spectral density along x of the steady (cv) model [m^2/s^3]"),
      number_option("--accel-density-y", "Q", [](auto& o) -> auto& { return o.tracker.motion.steady.acceleration_density_y; },
                    Range{0.0, 1e6}, "white-noise acceleration spectral density along y of the steady (cv) model [m^2/s^3]"),
      number_option("--manoeuvre-density", "Q",
                    [](auto& o) -> auto& { return o.tracker.motion.manoeuvre.acceleration_density; }, Range{0.0, 1e6},
                    "imm: white-noise acceleration density of the manoeuvring model, both axes [m^2/s^3]"),
      number_option("--quiet-time", "S", [](auto& o) -> auto& { return o.tracker.motion.manoeuvre.quiet_time; },
                    Range{0.0, 1e6, true}, "imm: mean time a body moves steadily before a manoeuvre [s]"),
      number_option("--manoeuvre-time", "S", [](auto& o) -> auto& { return o.tracker.motion.manoeuvre.manoeuvre_time; },
                    Range{0.0, 1e6, true}, "imm: mean duration of a manoeuvre [s]"),
      number_option("--relaxation-time", "S", [](auto& o) -> auto& { return o.tracker.motion.relaxation_time; },
                    Range{0.0, 1e6, true}, "relaxation: time constant of the velocity towards the belt's [s]"),
      number_option("--belt-speed", "V", [](auto& o) -> auto& { return o.tracker.management.belt_speed; },
                    positive_speed, "initial vx of new tracks until confirmed tracks have exited [m/s]"),
      number_option("--init-speed-sigma-x", "V",
                    [](auto& o) -> auto& { return o.tracker.management.initial_speed_sigma_x; }, positive_speed,
                    "uncertainty of a new track's vx [m/s]"),
      number_option("--init-speed-sigma-y", "V",
                    [](auto& o) -> auto& { return o.tracker.management.initial_speed_sigma_y; }, positive_speed,
                    "uncertainty of a new track's vy = 0 [m/s]"),
      integer_option("--speed-history", "N", [](auto& o) -> auto& { return o.tracker.management.speed_history; },
                     Range{1, 100000}, "new tracks start at the median vx of the last N exited confirmed tracks"),
      // Association and track management.
      number_option("--gate", "G", [](auto& o) -> auto& { return o.tracker.association.gate; },
                    Range{0.0, 1e3, true}, "chi-square gate on the squared Mahalanobis distance (13.8155: 99.9 %, 2 dof)"),
      number_option("--miss-cost", "C", [](auto& o) -> auto& { return o.tracker.association.miss_cost; },
                    Range{0.0, 1e6, true}, "cost of a track without measurement in a frame"),
      number_option("--birth-cost", "C", [](auto& o) -> auto& { return o.tracker.association.birth_cost; },
                    Range{0.0, 1e6, true}, "cost of starting a track from a measurement"),
      integer_option("--confirm-hits", "N", [](auto& o) -> auto& { return o.tracker.management.confirm_hits; },
                     Range{1, 1000}, "measurements before a track is confirmed (only confirmed tracks predict)"),
      integer_option("--max-misses", "N", [](auto& o) -> auto& { return o.tracker.management.max_misses; },
                     Range{0, 1000}, "consecutive misses inside the window after which a confirmed track is dropped"),
      // At 1 mm/s a body 2e6 m away reaches the jets within 2e9 s: every time stays writable.
      number_option("--min-exit-speed", "V", [](auto& o) -> auto& { return o.tracker.min_exit_speed; },
                    Range{1e-3, max_speed}, "exiting tracks slower than this along x get no prediction [m/s]"),
      // Outputs and protocol.
      path_option("--predictions", [](auto& o) -> auto& { return o.predictions_path; },
                  "CSV of predictions (docs/protocol.md)"),
      path_option("--commands", [](auto& o) -> auto& { return o.commands_path; },
                  "CSV of valve commands (docs/protocol.md)"),
      number_option("--timeout", "S", [](auto& o) -> auto& { return o.timeout; }, Range{0.0, 1e6, true},
                    "serve: give up after waiting this long for the next frame"),
      OptionSpec{"--quiet", nullptr, std::nullopt, [](const DaemonOptions&) { return std::string("off"); },
                 [](DaemonOptions& o, const std::string&) { o.quiet = true; }, "no summary on standard error"},
  };
  return table;
}

// The scene's geometry: no default, every run names it (scripts/make-geometry writes them all
// into the scene's tracker.args). --window-x-max defaults to --belt-end-x.
const std::vector<std::string>& scene_options() {
  static const std::vector<std::string> names = {"--bar-x", "--aim-z", "--jet-dir-x", "--jet-dir-z", "--belt-end-x",
                                                 "--release-z", "--nozzles", "--y-min", "--y-max", "--belt-speed"};
  return names;
}

bool is_scene_option(const std::string& name) {
  const auto& names = scene_options();
  return std::find(names.begin(), names.end(), name) != names.end();
}

const OptionSpec* find_option(const std::string& name) {
  for (const OptionSpec& spec : option_table()) {
    if (name == spec.name) return &spec;
  }
  return nullptr;
}

// The rules between options that no single range can say; each names the options and values.
void check_geometry(const TrackerParameters& p) {
  const auto given = [](const char* name, double value) { return std::string(name) + " " + exchange::short_number(value); };
  const auto refuse = [](const std::string& options, const char* rule) {
    throw UsageError("options " + options + ": " + rule);
  };
  const BeltFlight& flight = p.flight;
  if (!(p.management.window_x_max <= flight.belt_end_x)) {
    refuse(given("--window-x-max", p.management.window_x_max) + " and " + given("--belt-end-x", flight.belt_end_x),
           "the camera window must end at or before the belt end (--window-x-max <= --belt-end-x)");
  }
  if (!(flight.jets.x > flight.belt_end_x)) {
    refuse(given("--bar-x", flight.jets.x) + " and " + given("--belt-end-x", flight.belt_end_x),
           "the jets must lie behind the belt end (--bar-x > --belt-end-x)");
  }
  if (!(flight.jets.signed_distance(flight.belt_end_x, flight.release_z) < 0.0)) {
    refuse(given("--belt-end-x", flight.belt_end_x) + ", " + given("--release-z", flight.release_z) +
               " and the jets' plane (--bar-x, --aim-z, --jet-dir-x, --jet-dir-z)",
           "the flight must start before the jets' plane, or it never meets it");
  }
  if (!(p.bar.y_min < p.bar.y_max)) {
    refuse(given("--y-min", p.bar.y_min) + " and " + given("--y-max", p.bar.y_max), "the bar needs --y-min < --y-max");
  }
  if (!(p.valves.neighbor_radius <= p.bar.pitch())) {
    refuse(given("--neighbor-radius", p.valves.neighbor_radius) + " and the valve pitch " +
               exchange::short_number(p.bar.pitch()) + " m ((--y-max - --y-min) / --nozzles)",
           "a radius beyond the pitch would open both neighbours of every valve");
  }
}

// The arguments with every @FILE replaced by the words of FILE: whitespace-separated, '#' to
// the end of a line a comment (scripts/make-geometry writes the scene's flight this way).
// A word of the command line, and where it was written: "FILE:LINE" for one read from an
// @FILE, empty for one given on the command line itself.
struct Argument {
  std::string word;
  std::string origin;
};

std::vector<Argument> expand_argument_files(const std::vector<std::string>& arguments) {
  std::vector<Argument> expanded;
  for (const std::string& argument : arguments) {
    if (argument.size() < 2 || argument[0] != '@') {
      expanded.push_back({argument, ""});
      continue;
    }
    const std::string path = argument.substr(1);
    std::ifstream in(path);
    if (!in) throw UsageError("argument file " + path + ": cannot open it");
    std::string line;
    for (int number = 1; std::getline(in, line); ++number) {
      std::istringstream words(line.substr(0, line.find('#')));
      for (std::string word; words >> word;) {
        if (word[0] == '@') throw UsageError(path + ":" + std::to_string(number) + ": an argument file cannot name another ('" + word + "')");
        expanded.push_back({word, path + ":" + std::to_string(number)});
      }
    }
    if (in.bad()) throw UsageError("argument file " + path + ": read error");
  }
  return expanded;
}

}  // namespace

std::string usage_text() {
  std::ostringstream out;
  out << "usage: sorter-tracker serve EXCH_DIR [options]\n"
         "       sorter-tracker replay FRAMES_DIR [options]\n"
         "       sorter-tracker --help\n\n"
         "serve   answers every frame_%08d.txt the DEM publishes in EXCH_DIR with nozzles_%08d.txt\n"
         "        (lock-step, docs/protocol.md) and exits 0 when the DEM publishes 'end'.\n"
         "replay  tracks the frame_*.txt files of FRAMES_DIR in frame order, offline.\n"
         "Both give identical predictions and commands on the same frames. Units: m, s.\n\n"
         "options (default in brackets):\n";
  const DaemonOptions defaults;
  for (const OptionSpec& spec : option_table()) {
    std::string left = std::string("  ") + spec.name + (spec.value_name ? std::string(" ") + spec.value_name : "");
    if (left.size() < 28) left.resize(28, ' ');
    out << left << spec.help;
    if (spec.range) out << " (" << spec.range->text(spec.value_name) << ")";
    out << " [" << (is_scene_option(spec.name) ? std::string("the scene's")
                    : std::string(spec.name) == "--window-x-max" ? std::string("--belt-end-x")
                                                                  : spec.default_text(defaults))
        << "]\n";
  }
  out << "\nThe scene's geometry has no default: every run gives";
  for (const std::string& name : scene_options()) out << " " << name;
  out << "\n(scripts/make-geometry writes them for a scene into its tracker.args: @RUN/geometry/tracker.args).\n"
         "\nBetween options: --window-x-max <= --belt-end-x < --bar-x (the window ends at or before the\n"
         "belt end, the jets lie behind it); the release point (--belt-end-x, --release-z) lies before\n"
         "the jets' plane; --y-min < --y-max; --neighbor-radius <= the valve pitch\n"
         "(--y-max - --y-min) / --nozzles.\n"
         "\n--miss-cost and --birth-cost default to half the gate, so any gated pair is preferred\n"
         "to a miss plus a birth. @FILE stands for the options written in FILE (whitespace-separated,\n"
         "# starts a comment), e.g. the tracker.args that scripts/make-geometry writes for a scene;\n"
         "an option of such a file given again with another value is refused (exit status 2).\n"
         "The valves are timed for each body's crossing of the plane that holds the jets' axes: it\n"
         "rides the belt at its filtered velocity to --belt-end-x, then falls freely from --release-z\n"
         "(docs/separation.md); with vertical jets (--jet-dir-x 0) that is the plane x = --bar-x.\n"
         "\nExit status: 0 done; 1 the run stopped (bad input, a timeout, an exchange directory of an\n"
         "earlier run); 2 a bad command line (an unknown option, a value outside its range, options\n"
         "that contradict each other).\n";
  return out.str();
}

// Whether two spellings of an option's value say the same (0.075 and 7.5e-2 do).
bool same_value(const std::string& a, const std::string& b) {
  char* end_a = nullptr;
  char* end_b = nullptr;
  const double x = std::strtod(a.c_str(), &end_a), y = std::strtod(b.c_str(), &end_b);
  const bool numbers = !a.empty() && !b.empty() && *end_a == '\0' && *end_b == '\0';
  return numbers ? x == y : a == b;
}

DaemonOptions parse_command_line(const std::vector<std::string>& given) {
  const std::vector<Argument> arguments = expand_argument_files(given);
  DaemonOptions options;
  bool miss_given = false, birth_given = false;
  std::vector<std::string> positional;
  // An option of a settings file (@FILE) given again with another value: a contradiction, not
  // an override (the scene's geometry would silently lose). Repeats on the command line: last wins.
  std::map<std::string, Argument> first_value;
  for (std::size_t k = 0; k < arguments.size(); ++k) {
    const std::string& argument = arguments[k].word;
    if (argument == "--help" || argument == "-h") {
      options.mode = Mode::help;
      return options;
    }
    if (argument.rfind("--", 0) != 0) {
      positional.push_back(argument);
      continue;
    }
    const std::size_t equals = argument.find('=');
    const std::string name = argument.substr(0, equals);
    const OptionSpec* spec = find_option(name);
    if (!spec) throw UsageError("unknown option " + name + " (see sorter-tracker --help)");
    std::string value;
    const std::string& origin = arguments[k].origin;
    if (spec->value_name) {
      if (equals != std::string::npos) {
        value = argument.substr(equals + 1);
      } else if (k + 1 < arguments.size()) {
        value = arguments[++k].word;
      } else {
        throw UsageError("option " + name + " needs a value " + spec->value_name);
      }
    } else if (equals != std::string::npos) {
      throw UsageError("option " + name + " takes no value");
    }
    const auto earlier = first_value.find(name);
    if (earlier == first_value.end()) {
      first_value.emplace(name, Argument{value, origin});
    } else if ((!earlier->second.origin.empty() || !origin.empty()) && !same_value(earlier->second.word, value)) {
      const auto where = [](const std::string& at) { return at.empty() ? std::string("the command line") : at; };
      throw UsageError("option " + name + " " + value + " (" + where(origin) + ") contradicts " + name + " " +
                       earlier->second.word + " (" + where(earlier->second.origin) +
                       "): a settings file's option cannot be given again with another value");
    }
    spec->apply(options, value);
    miss_given |= name == "--miss-cost";
    birth_given |= name == "--birth-cost";
  }
  if (!miss_given) options.tracker.association.miss_cost = options.tracker.association.gate / 2.0;
  if (!birth_given) options.tracker.association.birth_cost = options.tracker.association.gate / 2.0;

  if (positional.empty()) throw UsageError("missing mode: serve EXCH_DIR or replay FRAMES_DIR (see --help)");
  if (positional[0] == "serve") {
    options.mode = Mode::serve;
  } else if (positional[0] == "replay") {
    options.mode = Mode::replay;
  } else {
    throw UsageError("unknown mode '" + positional[0] + "': expected serve or replay");
  }
  if (positional.size() != 2) throw UsageError("expected exactly one directory after " + positional[0]);
  options.directory = positional[1];
  std::string missing;
  for (const std::string& name : scene_options())
    if (!first_value.count(name)) missing += " " + name;
  if (!missing.empty()) {
    throw UsageError("the scene's geometry is missing:" + missing +
                     " (it has no default; scripts/make-geometry writes it for a scene: @RUN/geometry/tracker.args)");
  }
  if (!first_value.count("--window-x-max")) options.tracker.management.window_x_max = options.tracker.flight.belt_end_x;
  check_geometry(options.tracker);
  return options;
}

}  // namespace sorter::tracking
