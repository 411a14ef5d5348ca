// SPDX-License-Identifier: GPL-3.0-or-later
// The command line: no default for the scene's geometry, the paper's base case for the rest
// (docs/tracker.md, 'Options'), every option parsed, errors named.
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "sorter/tracking/options.h"
#include "sorter/tracking/tracker.h"
#include "test_scene.h"

using namespace sorter::tracking;

namespace {

// The test scene's geometry, then the test's own arguments (the last value of an option wins),
// leaving out the scene options named in `without` (a settings file of the test gives them).
DaemonOptions parse(const std::vector<std::string>& arguments, const std::vector<std::string>& without = {}) {
  const std::vector<std::string> scene = testing::test_scene_options();
  std::vector<std::string> all;
  for (std::size_t k = 0; k + 1 < scene.size(); k += 2) {
    if (std::find(without.begin(), without.end(), scene[k]) != without.end()) continue;
    all.insert(all.end(), {scene[k], scene[k + 1]});
  }
  all.insert(all.end(), arguments.begin(), arguments.end());
  return parse_command_line(all);
}

}  // namespace

TEST_CASE("the scene's geometry has no default, the rest are the paper's base case", "[options]") {
  CHECK_THROWS_WITH(parse_command_line({"replay", "frames"}),
                    Catch::Contains("the scene's geometry is missing: --bar-x --aim-z --jet-dir-x --jet-dir-z "
                                    "--belt-end-x --release-z --nozzles --y-min --y-max --belt-speed") &&
                        Catch::Contains("tracker.args"));
  CHECK_THROWS_WITH(parse({"replay", "frames"}, {"--belt-speed"}), Catch::EndsWith("missing: --belt-speed (it has no "
                                                                                   "default; scripts/make-geometry "
                                                                                   "writes it for a scene: "
                                                                                   "@RUN/geometry/tracker.args)"));
  const DaemonOptions o = parse({"replay", "frames", "--belt-end-x", "-0.002"});
  CHECK(o.mode == Mode::replay);
  CHECK(o.directory == "frames");
  CHECK(o.tracker.management.window_x_max == -0.002);  // the window ends at the belt end unless told
  CHECK(o.tracker.valves.duration == 0.005);
  CHECK(o.tracker.valves.eject_color == 1);
  CHECK(o.tracker.motion.measurement.sigma == 3e-4);  // the estimate's prior
  CHECK(o.tracker.estimate_measurement_noise);
  CHECK(o.tracker.motion.kind == MotionModelKind::interacting_multiple_model);
  CHECK(o.tracker.motion.manoeuvre.acceleration_density == 10.0);
  CHECK(o.tracker.motion.manoeuvre.quiet_time == 0.3);
  CHECK(o.tracker.motion.manoeuvre.manoeuvre_time == 0.02);
  CHECK(o.tracker.association.miss_cost == Approx(o.tracker.association.gate / 2));
  CHECK(o.timeout == 60.0);
  CHECK(o.predictions_path.empty());
}

TEST_CASE("options are parsed in both spellings", "[options]") {
  const DaemonOptions o = parse({"--bar-x", "0.08", "serve", "--window-x-max=-0.001", "exch",
                                              "--nozzles", "8", "--y-min", "-0.05", "--y-max=0.05",
                                              "--duration", "0.0025", "--eject-color", "2", "--gate", "9",
                                              "--measurement-sigma", "2e-4", "--accel-density-x", "0.5",
                                              "--accel-density-y", "0.25", "--predictions", "p.csv",
                                              "--commands=c.csv", "--timeout", "5", "--quiet"});
  CHECK(o.mode == Mode::serve);
  CHECK(o.directory == "exch");
  CHECK(o.tracker.flight.jets.x == 0.08);
  CHECK(o.tracker.management.window_x_max == -0.001);
  CHECK(o.tracker.bar.nozzles == 8);
  CHECK(o.tracker.bar.y_min == -0.05);
  CHECK(o.tracker.bar.y_max == 0.05);
  CHECK(o.tracker.valves.duration == 0.0025);
  CHECK(o.tracker.valves.eject_color == 2);
  CHECK(o.tracker.association.gate == 9.0);
  CHECK(o.tracker.association.birth_cost == 4.5);  // follows the gate
  CHECK(o.tracker.motion.measurement.sigma == 2e-4);
  CHECK_FALSE(o.tracker.estimate_measurement_noise);  // a number is the camera's: fixed
  CHECK(o.tracker.motion.steady.acceleration_density_x == 0.5);
  CHECK(o.tracker.motion.steady.acceleration_density_y == 0.25);
  CHECK(o.predictions_path == "p.csv");
  CHECK(o.commands_path == "c.csv");
  CHECK(o.timeout == 5.0);
  CHECK(o.quiet);
}

TEST_CASE("the jets' plane and the flight to it", "[options]") {
  const DaemonOptions vertical = parse({"replay", "d"});
  CHECK(vertical.tracker.flight.jets.dir_x == 0.0);  // the paper's plane x = bar
  CHECK(vertical.tracker.flight.jets.dir_z == 1.0);
  CHECK(vertical.tracker.flight.gravity == 9.81);
  const DaemonOptions o = parse({"replay", "d", "--aim-z", "-0.0265", "--jet-dir-x", "0.608",
                                              "--jet-dir-z", "0.794", "--release-z", "0.001", "--belt-end-x", "0.01",
                                              "--gravity", "9.8"});
  CHECK(o.tracker.flight.jets.z == -0.0265);
  CHECK(o.tracker.flight.jets.dir_x == 0.608);
  CHECK(o.tracker.flight.jets.dir_z == 0.794);
  CHECK(o.tracker.flight.release_z == 0.001);
  CHECK(o.tracker.flight.belt_end_x == 0.01);
  CHECK(o.tracker.flight.gravity == 9.8);
  CHECK_THROWS_WITH(parse({"replay", "d", "--jet-dir-z", "-1"}), Catch::Contains("--jet-dir-z"));
  CHECK_THROWS_WITH(parse({"replay", "d", "--gravity", "-9.81"}), Catch::Contains("--gravity"));
}

TEST_CASE("@FILE stands for the options written in it", "[options]") {
  const std::string path = "test_options_flight.args";
  {
    std::ofstream out(path);
    out << "# a scene's flight\n--aim-z -0.02   --jet-dir-x 0.5 # tilted\n\n--jet-dir-z 0.866\n";
  }
  const std::vector<std::string> in_file = {"--aim-z", "--jet-dir-x", "--jet-dir-z"};
  const DaemonOptions o = parse({"replay", "d", "@" + path, "--jet-dir-x", "5e-1", "--duration", "0.01"}, in_file);
  CHECK(o.tracker.flight.jets.z == -0.02);
  CHECK(o.tracker.flight.jets.dir_x == 0.5);  // the same value, spelled otherwise
  CHECK(o.tracker.flight.jets.dir_z == 0.866);
  CHECK(o.tracker.valves.duration == 0.01);
  // The scene's settings cannot be overridden by accident: another value is a contradiction,
  // named with the file and line it came from; repeats on the command line itself: last wins.
  CHECK_THROWS_WITH(parse({"replay", "d", "@" + path, "--jet-dir-x", "0.4"}, in_file),
                    Catch::Contains("option --jet-dir-x 0.4 (the command line) contradicts --jet-dir-x 0.5 (" +
                                    path + ":2)"));
  CHECK_THROWS_AS(parse({"replay", "d", "--aim-z=-0.03", "@" + path}, in_file), UsageError);
  CHECK(parse({"replay", "d", "--duration", "0.01", "--duration", "0.02"}).tracker.valves.duration ==
        0.02);
  CHECK_THROWS_WITH(parse({"replay", "d", "@no-such-file.args"}),
                    Catch::Contains("no-such-file.args") && Catch::Contains("cannot open"));
  {
    std::ofstream out(path);
    out << "--aim-z -0.02\n@other.args\n";
  }
  CHECK_THROWS_WITH(parse({"replay", "d", "@" + path}), Catch::Contains(path + ":2:"));
  std::remove(path.c_str());
}

TEST_CASE("bad command lines are refused with the offending argument", "[options]") {
  CHECK_THROWS_WITH(parse({"replay", "d", "--bar-y", "1"}), Catch::Contains("--bar-y"));
  CHECK_THROWS_WITH(parse({"replay", "d", "--bar-x", "fast"}), Catch::Contains("'fast'"));
  CHECK_THROWS_WITH(parse({"replay", "d", "--bar-x", "nan"}), Catch::Contains("finite"));
  CHECK_THROWS_WITH(parse({"replay", "d", "--nozzles", "1.5"}), Catch::Contains("integer"));
  CHECK_THROWS_WITH(parse({"replay", "d", "--duration"}), Catch::Contains("needs a value"));
  CHECK_THROWS_WITH(parse({"watch", "d"}), Catch::Contains("'watch'"));
  CHECK_THROWS_WITH(parse({"replay"}), Catch::Contains("one directory"));
  CHECK_THROWS_AS(parse({}), UsageError);
  CHECK(parse({"serve", "d", "--help"}).mode == Mode::help);
}

TEST_CASE("the motion model and the measurement noise", "[options]") {
  const DaemonOptions cv = parse({"replay", "d", "--motion-model", "cv", "--measurement-sigma", "1e-5"});
  CHECK(cv.tracker.motion.kind == MotionModelKind::constant_velocity);
  CHECK(cv.tracker.motion.measurement.sigma == 1e-5);
  const DaemonOptions imm = parse({"replay", "d", "--measurement-sigma", "1e-5", "--measurement-sigma", "auto",
                                   "--manoeuvre-density", "3", "--quiet-time", "0.5", "--manoeuvre-time", "0.01"});
  CHECK(imm.tracker.estimate_measurement_noise);  // the last one given wins
  CHECK(imm.tracker.motion.measurement.sigma == 3e-4);
  CHECK(imm.tracker.motion.manoeuvre.acceleration_density == 3.0);
  CHECK(imm.tracker.motion.manoeuvre.quiet_time == 0.5);
  CHECK(imm.tracker.motion.manoeuvre.manoeuvre_time == 0.01);
  CHECK_THROWS_WITH(parse({"replay", "d", "--motion-model", "ca"}),
                    Catch::Equals("option --motion-model NAME: expected cv, imm or relaxation, found 'ca'"));
  const DaemonOptions relaxation = parse({"replay", "d", "--motion-model", "relaxation", "--relaxation-time", "0.05"});
  CHECK(relaxation.tracker.motion.kind == MotionModelKind::belt_relaxation);
  CHECK(relaxation.tracker.motion.relaxation_time == 0.05);
  CHECK_THROWS_WITH(parse({"replay", "d", "--relaxation-time", "0"}), Catch::Contains("0 < S <= 1e6"));
  CHECK_THROWS_WITH(parse({"replay", "d", "--measurement-sigma", "nan"}),
                    Catch::Contains("expected 'auto' or a finite number 1e-9 <= M <= 0.01, found 'nan'"));
  CHECK_THROWS_WITH(parse({"replay", "d", "--quiet-time", "0"}), Catch::Contains("0 < S <= 1e6"));
  CHECK_THROWS_WITH(parse({"replay", "d", "--manoeuvre-density", "-1"}), Catch::Contains("0 <= Q <= 1e6"));
}

TEST_CASE("help lists every option with its default", "[options]") {
  const std::string help = usage_text();
  for (const char* option : {"--bar-x", "--window-x-max", "--nozzles", "--y-min", "--y-max", "--duration",
                             "--eject-color", "--measurement-sigma", "--accel-density-x", "--accel-density-y",
                             "--motion-model", "--manoeuvre-density", "--quiet-time", "--manoeuvre-time",
                             "--relaxation-time",
                             "--gate", "--predictions", "--commands", "--timeout"}) {
    CHECK_THAT(help, Catch::Contains(option));
  }
  CHECK_THAT(help, Catch::Contains("--bar-x M") && Catch::Contains("[the scene's]"));
  CHECK_THAT(help, Catch::Contains("The scene's geometry has no default"));
  CHECK_THAT(help, Catch::Contains("[0.005]"));
  CHECK_THAT(help, Catch::Contains("docs/protocol.md"));  // where the files are specified
}

namespace {

// The accepted range of every option (docs/tracker.md, 'Options'): the extremes it accepts and
// the nearest values it refuses; `context` makes the rest of the command line consistent.
struct RangeCase {
  const char* option;
  const char* lowest;
  const char* highest;
  const char* below;  ///< nullptr: no value below the range is a number of the option's type
  const char* above;
  std::vector<std::string> context;
};

const std::vector<RangeCase> range_cases = {
    {"--bar-x", "-999999", "1e6", "-1e6", "1.000001e6", {"--belt-end-x", "-1e6", "--window-x-max", "-1e6"}},
    {"--aim-z", "-1e6", "1e6", "-1.000001e6", "1.000001e6", {}},
    {"--jet-dir-x", "-1e6", "1e6", "-1.000001e6", "1.000001e6", {}},
    {"--jet-dir-z", "1e-300", "1e6", "0", "1.000001e6", {}},
    {"--belt-end-x", "-1e6", "0.0749", "-1.000001e6", "0.075", {"--window-x-max", "-1e6"}},
    {"--release-z", "-1e6", "1e6", "-1.000001e6", "1.000001e6", {}},
    {"--gravity", "0", "1000", "-1e-9", "1000.001", {}},
    {"--window-x-max", "-1e6", "0", "-1.000001e6", "1e-9", {}},
    {"--nozzles", "1", "100000", "0", "100001", {}},
    {"--y-min", "-1e6", "0.0899", "-1.000001e6", "0.09", {}},
    {"--y-max", "-0.0899", "1e6", "-0.09", "1.000001e6", {}},
    {"--duration", "1e-9", "1", "0", "1.000001", {}},
    {"--eject-color", "0", "255", "-1", "256", {}},
    {"--neighbor-radius", "0", "0.01125", "-1e-9", "0.0113", {}},
    {"--measurement-sigma", "1e-9", "0.01", "9e-10", "0.0101", {}},
    {"--accel-density-x", "0", "1e6", "-1e-9", "1.000001e6", {}},
    {"--accel-density-y", "0", "1e6", "-1e-9", "1.000001e6", {}},
    {"--manoeuvre-density", "0", "1e6", "-1e-9", "1.000001e6", {}},
    {"--quiet-time", "1e-9", "1e6", "0", "1.000001e6", {}},
    {"--manoeuvre-time", "1e-9", "1e6", "0", "1.000001e6", {}},
    {"--relaxation-time", "1e-9", "1e6", "0", "1.000001e6", {}},
    {"--belt-speed", "1e-9", "1000", "0", "1000.001", {}},
    {"--init-speed-sigma-x", "1e-9", "1000", "0", "1000.001", {}},
    {"--init-speed-sigma-y", "1e-9", "1000", "0", "1000.001", {}},
    {"--speed-history", "1", "100000", "0", "100001", {}},
    {"--gate", "1e-9", "1000", "0", "1000.001", {}},
    {"--miss-cost", "1e-9", "1e6", "0", "1.000001e6", {}},
    {"--birth-cost", "1e-9", "1e6", "0", "1.000001e6", {}},
    {"--confirm-hits", "1", "1000", "0", "1001", {}},
    {"--max-misses", "0", "1000", "-1", "1001", {}},
    {"--min-exit-speed", "0.001", "1000", "0.000999", "1000.001", {}},
    {"--timeout", "1e-9", "1e6", "0", "1.000001e6", {}},
};

DaemonOptions parse_with(const RangeCase& c, const char* value) {
  std::vector<std::string> arguments = {"serve", "d"};
  arguments.insert(arguments.end(), c.context.begin(), c.context.end());
  arguments.push_back(c.option);
  arguments.push_back(value);
  return parse(arguments);
}

}  // namespace

TEST_CASE("every option is checked against its range, naming the option, the value and the range", "[options]") {
  for (const RangeCase& c : range_cases) {
    INFO(c.option);
    for (const char* accepted : {c.lowest, c.highest}) {
      INFO("accepted " << accepted);
      const DaemonOptions o = parse_with(c, accepted);
      // Whatever the command line accepts makes a tracker: no range error is left for the run.
      CHECK_NOTHROW(Tracker{o.tracker});
    }
    for (const char* refused : {c.below, c.above}) {
      if (!refused) continue;
      INFO("refused " << refused);
      CHECK_THROWS_AS(parse_with(c, refused), UsageError);
      CHECK_THROWS_WITH(parse_with(c, refused), Catch::Contains(c.option) && Catch::Contains(refused));
    }
  }
}

TEST_CASE("the nonsense of issue 21 is refused with the accepted range", "[options]") {
  CHECK_THROWS_WITH(parse({"replay", "d", "--eject-color", "-1"}),
                    Catch::Contains("--eject-color") && Catch::Contains("'-1'") && Catch::Contains("0 <= C <= 255"));
  CHECK_THROWS_WITH(parse({"replay", "d", "--eject-color", "300"}), Catch::Contains("0 <= C <= 255"));
  CHECK_THROWS_WITH(parse({"replay", "d", "--speed-history", "-5"}),
                    Catch::Contains("--speed-history") && Catch::Contains("1 <= N <= 100000"));
  CHECK_THROWS_WITH(parse({"replay", "d", "--duration", "0"}), Catch::Contains("0 < S <= 1"));
  CHECK_THROWS_WITH(parse({"replay", "d", "--nozzles", "99999999999"}),
                    Catch::Contains("--nozzles") && Catch::Contains("1 <= N <= 100000"));
}

TEST_CASE("the geometry must be consistent: window, belt end, jets, valves", "[options]") {
  CHECK_THROWS_WITH(parse({"replay", "d", "--bar-x", "-0.5"}),
                    Catch::Contains("--bar-x -0.5") && Catch::Contains("--belt-end-x 0"));
  CHECK_THROWS_WITH(parse({"replay", "d", "--window-x-max", "1"}),
                    Catch::Contains("--window-x-max 1") && Catch::Contains("--belt-end-x 0"));
  CHECK_THROWS_WITH(parse({"replay", "d", "--belt-end-x", "0.1"}), Catch::Contains("--bar-x 0.075"));
  CHECK_THROWS_WITH(parse({"replay", "d", "--y-min", "0.1"}),
                    Catch::Contains("--y-min 0.1") && Catch::Contains("--y-max 0.09"));
  CHECK_THROWS_WITH(parse({"replay", "d", "--nozzles", "32", "--neighbor-radius", "0.006"}),
                    Catch::Contains("--neighbor-radius 0.006") && Catch::Contains("pitch"));
  // Jets tilted so far that the belt end lies beyond their plane: the flight never meets it.
  CHECK_THROWS_WITH(parse({"replay", "d", "--jet-dir-x", "1", "--jet-dir-z", "0.01", "--aim-z", "1"}),
                    Catch::Contains("--release-z") && Catch::Contains("plane"));
  // A window that ends before the belt end, and a belt end moved with the jets, are fine.
  CHECK_NOTHROW(parse({"replay", "d", "--window-x-max", "-0.01", "--belt-end-x", "0.05", "--bar-x", "0.12"}));
}
