// SPDX-License-Identifier: GPL-3.0-or-later
// serve and replay: identical outputs on the same frames, the CSVs of docs/protocol.md, bad input.
#include <sys/wait.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <boost/filesystem.hpp>
#include <catch2/catch.hpp>

#include "sorter/exchange/exchange_directory.h"
#include "sorter/tracking/daemon.h"
#include "synthetic_belt.h"
#include "test_scene.h"

using namespace sorter::tracking;
namespace fs = boost::filesystem;
namespace exchange = sorter::exchange;

namespace {

struct TemporaryDirectory {
  fs::path path = fs::temp_directory_path() / fs::unique_path("sorter-tracker-test-%%%%-%%%%-%%%%");
  TemporaryDirectory() { fs::create_directories(path); }
  ~TemporaryDirectory() {
    boost::system::error_code ignored;
    fs::remove_all(path, ignored);
  }
};

std::string read(const fs::path& p) {
  std::ifstream in(p.string());
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

void write_file(const fs::path& p, const std::string& text) {
  std::ofstream out(p.string());
  out << text;
}

DaemonOptions options_for(Mode mode, const fs::path& directory, const fs::path& outputs) {
  std::vector<std::string> arguments = testing::test_scene_options();
  arguments.insert(arguments.end(), {mode == Mode::serve ? "serve" : "replay", directory.string()});
  DaemonOptions o = parse_command_line(arguments);
  o.predictions_path = (outputs / "predictions.csv").string();
  o.commands_path = (outputs / "commands.csv").string();
  o.timeout = 20.0;
  return o;
}

// The shell command that starts the sorter-tracker executable serving `directory` in the test scene.
std::string serve_command(const fs::path& directory) {
  std::string command = std::string(SORTER_TRACKER_EXECUTABLE) + " serve " + directory.string();
  for (const std::string& word : testing::test_scene_options()) command += " " + word;
  return command;
}

testing::BeltScene small_scene() {
  testing::BeltSceneParameters p;
  p.duration = 0.6;
  p.seed = 5;
  return testing::make_belt_scene(p);
}

}  // namespace

TEST_CASE("serve in lock-step and replay give identical predictions and commands", "[daemon]") {
  const testing::BeltScene scene = small_scene();
  TemporaryDirectory exchange_dir, serve_out, replay_out;

  RunSummary served;
  std::thread daemon([&] { served = run_serve(options_for(Mode::serve, exchange_dir.path, serve_out.path)); });
  // The DEM's side: publish a frame under the lock rule, wait for its answer, go on.
  const exchange::ExchangeDirectory dem(exchange_dir.path);
  std::vector<exchange::NozzleCommands> answers;
  for (const exchange::Frame& frame : scene.frames) {
    dem.write_frame(frame);
    answers.push_back(dem.wait_nozzle_commands(frame.index));
  }
  dem.write_end();
  daemon.join();

  const RunSummary replayed = run_replay(options_for(Mode::replay, exchange_dir.path, replay_out.path));
  CHECK(served.frames == static_cast<long>(scene.frames.size()));
  CHECK(replayed.frames == served.frames);
  REQUIRE(served.predictions > 50);
  CHECK(served.commands > 5);

  const std::string predictions = read(serve_out.path / "predictions.csv");
  const std::string commands = read(serve_out.path / "commands.csv");
  CHECK(predictions == read(replay_out.path / "predictions.csv"));
  CHECK(commands == read(replay_out.path / "commands.csv"));

  const std::vector<std::string> prediction_lines = lines(predictions);
  CHECK(prediction_lines.front() == "track,color,t_exit,x_exit,y_exit,vx,vy,t_bar,y_bar,nozzle,last_frame,last_row");
  CHECK(static_cast<long>(prediction_lines.size()) == served.predictions + 1);
  const std::vector<std::string> command_lines = lines(commands);
  CHECK(command_lines.front() == "frame,nozzle,t_open,t_close");

  // The nozzle files the DEM received say the same as the commands CSV.
  std::size_t row = 1;
  for (const exchange::NozzleCommands& answer : answers) {
    for (const exchange::ValveCommand& c : answer.commands) {
      REQUIRE(row < command_lines.size());
      std::istringstream fields(command_lines[row++]);
      std::string frame, valve, t_open, t_close;
      std::getline(fields, frame, ',');
      std::getline(fields, valve, ',');
      std::getline(fields, t_open, ',');
      std::getline(fields, t_close, ',');
      CHECK(std::stol(frame) == answer.frame);
      CHECK(std::stoi(valve) == c.valve);
      CHECK(std::stod(t_open) == Approx(c.t_open).margin(1e-7));
      CHECK(std::stod(t_close) == Approx(c.t_close).margin(1e-7));
      CHECK(c.t_close - c.t_open == Approx(0.005).margin(2e-7));
    }
  }
  CHECK(row == command_lines.size());
}

TEST_CASE("the sorter-tracker executable serves a DEM running in another process", "[daemon]") {
  const testing::BeltScene scene = small_scene();
  TemporaryDirectory exchange_dir, serve_out, replay_out;
  const std::string command = serve_command(exchange_dir.path) + " --quiet --timeout 20 --predictions " + (serve_out.path / "p.csv").string() +
                              " --commands " + (serve_out.path / "c.csv").string();
  int status = -1;
  std::thread daemon([&] { status = std::system(command.c_str()); });
  const exchange::ExchangeDirectory dem(exchange_dir.path);
  long commands = 0;
  for (const exchange::Frame& frame : scene.frames) {
    dem.write_frame(frame);
    commands += static_cast<long>(dem.wait_nozzle_commands(frame.index).commands.size());
  }
  dem.write_end();
  daemon.join();
  CHECK(status == 0);
  CHECK(commands > 5);

  DaemonOptions o = options_for(Mode::replay, exchange_dir.path, replay_out.path);
  run_replay(o);
  CHECK(read(serve_out.path / "p.csv") == read(replay_out.path / "predictions.csv"));
  CHECK(read(serve_out.path / "c.csv") == read(replay_out.path / "commands.csv"));
}

TEST_CASE("a malformed frame stops replay naming file and line, keeping earlier outputs", "[daemon]") {
  const testing::BeltScene scene = small_scene();
  struct Case {
    const char* what;
    std::string text;
    const char* line;
    const char* message;
  };
  const std::vector<Case> cases = {
      // The missing third particle line is line 6.
      {"count too large", "frame 60\ntime 0.300000000\ncount 3\n-0.05 0.01 1\n-0.04 0.02 0\n", ":6:", "expected 3 particle lines"},
      {"count too small", "frame 60\ntime 0.300000000\ncount 1\n-0.05 0.01 1\n-0.04 0.02 0\n", ":5:", "expected the end"},
      {"not a number", "frame 60\ntime 0.300000000\ncount 1\n-0.05 abc 1\n", ":4:", "y [m]"},
      {"NaN", "frame 60\ntime 0.300000000\ncount 1\nnan 0.01 1\n", ":4:", "finite"},
      {"y beyond a camera's range", "frame 60\ntime 0.300000000\ncount 1\n-0.05 1e200 1\n", ":4:", "from -1e6 to 1e6"},
      {"missing header", "frame 60\ncount 1\n-0.05 0.01 1\n", ":2:", "'time <value>'"},
      {"time going backwards", "frame 60\ntime 0.100000000\ncount 0\n", ":2:", "expected a time after"},
  };
  for (const Case& c : cases) {
    SECTION(c.what) {
      TemporaryDirectory frames, out;
      for (long k = 0; k < 60; ++k) {
        write_file(frames.path / exchange::frame_file_name(k), exchange::format_frame(scene.frames[k]));
      }
      write_file(frames.path / exchange::frame_file_name(60), c.text);
      write_file(frames.path / exchange::frame_file_name(61), exchange::format_frame(scene.frames[61]));
      // What the first 60 frames decide, from a clean run over them alone.
      TemporaryDirectory clean_frames, clean_out;
      for (long k = 0; k < 60; ++k) {
        write_file(clean_frames.path / exchange::frame_file_name(k), exchange::format_frame(scene.frames[k]));
      }
      const RunSummary clean = run_replay(options_for(Mode::replay, clean_frames.path, clean_out.path));
      REQUIRE(clean.predictions > 0);

      const std::string bad_file = (frames.path / exchange::frame_file_name(60)).string();
      try {
        run_replay(options_for(Mode::replay, frames.path, out.path));
        FAIL("replay accepted " << c.what);
      } catch (const RunError& error) {
        const std::string message = error.what();
        CHECK_THAT(message, Catch::Contains(bad_file + c.line));
        CHECK_THAT(message, Catch::Contains(c.message));
        CHECK_THAT(message, Catch::Contains("up to frame 59"));
        CHECK(error.summary().frames == 60);
      }
      CHECK(read(out.path / "predictions.csv") == read(clean_out.path / "predictions.csv"));
      CHECK(read(out.path / "commands.csv") == read(clean_out.path / "commands.csv"));
    }
  }
}

TEST_CASE("serve ends on a refused frame without answering it", "[daemon]") {
  // docs/protocol.md, 'Order of operations': the tracker never answers a frame it refuses; it
  // stops naming the file and the line, and the DEM times out waiting for the answer.
  const testing::BeltScene scene = small_scene();
  TemporaryDirectory exchange_dir, out;
  std::string served_error;
  std::thread daemon([&] {
    try {
      run_serve(options_for(Mode::serve, exchange_dir.path, out.path));
    } catch (const RunError& error) {
      served_error = error.what();
    }
  });
  const exchange::ExchangeDirectory dem(exchange_dir.path);
  for (long k = 0; k < 5; ++k) {
    dem.write_frame(scene.frames[k]);
    dem.wait_nozzle_commands(k);
  }
  dem.publish(exchange::frame_file_name(5), "frame 5\ntime 0.025000000\ncount 1\n-0.05 1e200 1\n");
  exchange::ExchangeOptions impatient;
  impatient.timeout = std::chrono::duration<double>(1.0);
  CHECK_THROWS_AS(exchange::ExchangeDirectory(exchange_dir.path, impatient).wait_nozzle_commands(5),
                  exchange::ExchangeTimeout);
  daemon.join();
  CHECK_THAT(served_error, Catch::Contains((exchange_dir.path / "frame_00000005.txt").string() + ":4:"));
  CHECK_THAT(served_error, Catch::Contains("from -1e6 to 1e6"));
  CHECK_THAT(served_error, Catch::Contains("up to frame 4"));
  CHECK_FALSE(fs::exists(exchange_dir.path / exchange::nozzle_file_name(5)));
}

TEST_CASE("a prediction that cannot be written leaves no torn row and names the file", "[daemon]") {
  TemporaryDirectory out;
  const std::string path = (out.path / "predictions.csv").string();
  FrameResult result;
  Prediction p;
  p.y_exit = 1e200;  // beyond what the CSV's fixed decimals can spell
  result.predictions.push_back(p);
  {
    ResultWriter writer(path, "");
    CHECK_THROWS_WITH(writer.write(result), Catch::Contains(path) && Catch::Contains("track 0"));
  }  // closed: whatever it buffered is in the file now
  CHECK(read(path) == std::string(ResultWriter::predictions_header) + "\n");
}

TEST_CASE("serve refuses an exchange directory of an earlier run before it touches its outputs", "[daemon]") {
  const testing::BeltScene scene = small_scene();
  // An old recording (frames and end), an old end alone, a full old run with its answers.
  for (const char* kind : {"recording", "end", "full run"}) {
    SECTION(kind) {
      TemporaryDirectory exchange_dir, out;
      const exchange::ExchangeDirectory old_run(exchange_dir.path);
      const std::string what = kind;
      if (what != "end") {
        for (long k = 0; k < 10; ++k) {
          old_run.write_frame(scene.frames[k]);
          if (what == "full run") old_run.write_nozzle_commands(exchange::NozzleCommands{k, {}});
        }
      }
      old_run.write_end();
      const DaemonOptions o = options_for(Mode::serve, exchange_dir.path, out.path);
      write_file(o.predictions_path, "kept\n");
      CHECK_THROWS_WITH(run_serve(o), Catch::Contains(exchange_dir.path.string() + " already holds end") &&
                                          Catch::Contains("give every run a fresh directory"));
      CHECK(read(o.predictions_path) == "kept\n");
      CHECK_FALSE(fs::exists(o.commands_path));
    }
  }
}

TEST_CASE("the sorter-tracker executable exits 1 on an old end instead of serving nothing", "[daemon]") {
  TemporaryDirectory exchange_dir;
  exchange::ExchangeDirectory(exchange_dir.path).write_end();
  const std::string command = serve_command(exchange_dir.path) + " --timeout 5 2> " + (exchange_dir.path / "stderr.txt").string();
  const int status = std::system(command.c_str());
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 1);
  CHECK_THAT(read(exchange_dir.path / "stderr.txt"), Catch::Contains("give every run a fresh directory"));
}

TEST_CASE("serve's timeout on a stale lock says so", "[daemon]") {
  TemporaryDirectory exchange_dir, out;
  write_file(exchange_dir.path / "frame_00000000.txt.lock", "");
  DaemonOptions o = options_for(Mode::serve, exchange_dir.path, out.path);
  o.timeout = 0.2;
  CHECK_THROWS_WITH(run_serve(o), Catch::Contains("frame_00000000.txt.lock has been held for"));
}

TEST_CASE("serve gives up with the awaited file's name when the DEM is silent", "[daemon]") {
  TemporaryDirectory exchange_dir, out;
  DaemonOptions o = options_for(Mode::serve, exchange_dir.path, out.path);
  o.timeout = 0.2;
  CHECK_THROWS_WITH(run_serve(o), Catch::Contains("frame_00000000.txt"));
}

TEST_CASE("replay of an empty directory writes the headers only", "[daemon]") {
  TemporaryDirectory frames, out;
  const RunSummary s = run_replay(options_for(Mode::replay, frames.path, out.path));
  CHECK(s.frames == 0);
  CHECK(read(out.path / "predictions.csv") == std::string(ResultWriter::predictions_header) + "\n");
  CHECK(read(out.path / "commands.csv") == std::string(ResultWriter::commands_header) + "\n");
  CHECK_THROWS_AS(run_replay(options_for(Mode::replay, frames.path / "missing", out.path)), RunError);
}
