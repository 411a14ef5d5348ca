// SPDX-License-Identifier: GPL-3.0-or-later
// sorter-bench-tracker: the tracker's benchmarks (docs/benchmarks.md, "Tracker").
//   assignment [REPEATS]  dense random n x n costs, ours against scipy's linear_sum_assignment
//                         on the same matrices in the same run; optimal costs compared
//   frames [SECONDS [N]]  time per frame against the number of particles in the window (or N), 200 Hz
//   replay [SECONDS [N]]  the same streams written as recordings and replayed as `sorter-tracker
//                         replay` does (files read, parsed, tracked, CSVs written): frames per second
//   memory [HOURS]        resident memory over a long replay-like run (parse, track, write)
//   coincident [N]        N detections at one point against N spread over the window, frame by
//                         frame side by side in one run (docs/tracker.md, "Numerical stability")
//   extremes              empty, single, crowded, coincident, too fast, dropped frames and noisy
//                         cameras: coverage, error at the jets and CPU per frame (docs/stability.md)
// Run on a quiet machine with `nice`; quote ratios, not absolute times.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <boost/filesystem.hpp>

#include "sorter/exchange/frame_file.h"
#include "sorter/tracking/assignment.h"
#include "sorter/tracking/daemon.h"
#include "sorter/tracking/tracker.h"

namespace fs = boost::filesystem;
using namespace sorter::tracking;
using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// CPU time of this thread: unlike wall time, it does not count the ticks that a shared,
// loaded machine gives to other processes.
double thread_cpu_seconds() {
  timespec now{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

// CPU time of the process (run_replay is single-threaded, as the tracker is).
double process_cpu_seconds() {
  timespec now{};
  ::clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &now);
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

double percentile(std::vector<double> v, double f) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::lround(f * static_cast<double>(v.size() - 1)))];
}

int run_assignment(int repeats) {
  const std::vector<int> sizes = {100, 500, 1000, 2000};
  const int matrices = 3;
  const fs::path scratch = fs::temp_directory_path() / fs::unique_path("sorter-bench-lap-%%%%-%%%%");
  fs::create_directories(scratch);
  std::mt19937_64 rng(2018);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  AssignmentSolver solver;
  std::printf("# dense uniform [0,1) costs, %d matrices per n, best of %d calls each; times in ms\n", matrices,
              repeats);
  std::printf("%6s | %10s %10s %7s | %10s %10s %7s | %s\n", "n", "ours_cpu", "scipy_cpu", "ratio", "ours_wall",
              "scipy_wall", "ratio", "same optimal cost");
  for (const int n : sizes) {
    std::vector<std::vector<double>> costs(matrices, std::vector<double>(static_cast<std::size_t>(n) * n));
    const auto matrix_file = [&](int m) { return scratch / ("costs_" + std::to_string(n) + "_" + std::to_string(m) + ".f64"); };
    for (int m = 0; m < matrices; ++m) {
      for (double& c : costs[m]) c = uniform(rng);
      std::ofstream out(matrix_file(m).string(), std::ios::binary);
      out.write(reinterpret_cast<const char*>(costs[m].data()), static_cast<std::streamsize>(costs[m].size() * sizeof(double)));
    }
    // Per matrix: scipy's calls, then ours, so both see the machine in the same state.
    for (int m = 0; m < matrices; ++m) {
      const std::string command = std::string("/usr/bin/python3 ") + SORTER_SCIPY_HELPER + " " +
                                  std::to_string(repeats) + " " + std::to_string(n) + " " + matrix_file(m).string();
      FILE* scipy = ::popen(command.c_str(), "r");
      if (!scipy) throw std::runtime_error("cannot run " + command);
      double scipy_wall = 0.0, scipy_cpu = 0.0, scipy_cost = 0.0;
      const int fields = std::fscanf(scipy, "%lf %lf %lf", &scipy_wall, &scipy_cpu, &scipy_cost);
      if (::pclose(scipy) != 0 || fields != 3) throw std::runtime_error(command + " failed");

      double best_wall = 1e300, best_cpu = 1e300, cost = 0.0;
      for (int r = 0; r < repeats; ++r) {
        const double cpu = thread_cpu_seconds();
        const auto start = Clock::now();
        cost = solver.solve(CostView{costs[m].data(), n, n}).cost;
        best_wall = std::min(best_wall, seconds_since(start));
        best_cpu = std::min(best_cpu, thread_cpu_seconds() - cpu);
      }
      const bool same = std::fabs(cost - scipy_cost) <= 1e-9 * std::max(1.0, std::fabs(cost));
      std::printf("%6d | %10.3f %10.3f %7.2f | %10.3f %10.3f %7.2f | %s (%.12g vs %.12g)\n", n, best_cpu * 1e3,
                  scipy_cpu * 1e3, scipy_cpu / best_cpu, best_wall * 1e3, scipy_wall * 1e3, scipy_wall / best_wall,
                  same ? "yes" : "NO", cost, scipy_cost);
      std::fflush(stdout);
      if (!same) return 1;
    }
  }
  fs::remove_all(scratch);
  return 0;
}

// A steady stream that keeps about `in_window` particles in the camera window: particles
// enter at x = -W at a constant rate, move at their own speed near the belt's with a small
// lateral drift; centroids get 0.1 mm of noise; rows are shuffled, no ids.
class SteadyStream {
public:
  static constexpr double belt_speed = 1.1;  ///< [m/s]; bodies ride at 0.9 to 1 times it

  SteadyStream(int in_window, unsigned seed) : rng_(seed), rate_(in_window * mean_speed / window) {}

  sorter::exchange::Frame next(long index, double t) {
    while (next_arrival_ <= t) {
      particles_.push_back({next_arrival_, (2.0 * unit_(rng_) - 1.0) * 0.088, belt_speed * (1.0 - 0.1 * unit_(rng_)),
                            0.02 * normal_(rng_), unit_(rng_) < 0.2 ? 1 : 0});
      next_arrival_ += -std::log(1.0 - unit_(rng_)) / rate_;
    }
    sorter::exchange::Frame frame;
    frame.index = index;
    frame.time = t;
    std::size_t kept = 0;
    for (const Particle& p : particles_) {
      const double x = -window + p.vx * (t - p.t_enter);
      if (x > 0.0) continue;  // past the belt end: gone for good
      particles_[kept++] = p;
      frame.detections.push_back({x + 1e-4 * normal_(rng_), p.y + p.vy * (t - p.t_enter) + 1e-4 * normal_(rng_),
                                  p.color, 0.0, 0.0});
    }
    particles_.resize(kept);
    std::shuffle(frame.detections.begin(), frame.detections.end(), rng_);
    return frame;
  }

private:
  struct Particle {
    double t_enter, y, vx, vy;
    int color;
  };
  static constexpr double window = 0.1, mean_speed = 1.045;  // the mean of belt_speed (1 - 0.1 u)
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> unit_{0.0, 1.0};
  std::normal_distribution<double> normal_{0.0, 1.0};
  double rate_;
  double next_arrival_ = 0.0;
  std::vector<Particle> particles_;
};

// The benchmark stream's scene: 16 valves across its belt, vertical jets 75 mm past the belt end
// (x = 0), where the camera window ends.
TrackerParameters bench_scene() {
  TrackerParameters p;
  p.bar = NozzleBar{-0.09, 0.09, 16};
  p.flight.jets = JetPlane{0.075, 0.0, 0.0, 1.0};
  p.flight.belt_end_x = 0.0;
  p.flight.release_z = 0.0;
  p.management.window_x_max = 0.0;
  p.management.belt_speed = SteadyStream::belt_speed;
  return p;
}

int run_frames(double seconds, const std::vector<int>& counts) {
  const double frame_rate = 200.0;
  std::printf("# per-frame time of Tracker::process [ms], 200 Hz, after %.1f s of warm-up; %.1f s timed\n", 0.3, seconds);
  std::printf("%5s %9s | %9s %9s %9s %9s | %9s %9s %9s | %9s %11s %8s\n", "model", "in_window", "wall_med",
              "wall_p90", "wall_p99", "wall_max", "cpu_med", "cpu_p99", "cpu_max", "parse_med", "predictions",
              "cluster");
  // Both motion models on the same stream, one after the other: a side-by-side ratio.
  const MotionModelKind models[] = {MotionModelKind::constant_velocity, MotionModelKind::interacting_multiple_model};
  for (const int n : counts) for (const MotionModelKind kind : models) {
    SteadyStream stream(n, 42);
    TrackerParameters parameters = bench_scene();
    parameters.motion.kind = kind;
    Tracker tracker{parameters};
    std::vector<double> times, cpu_times, parse_times;
    long predictions = 0;
    int largest_cluster = 0;
    double mean_count = 0.0;
    const long warm_up = static_cast<long>(0.3 * frame_rate);
    const long frames = warm_up + static_cast<long>(seconds * frame_rate);
    for (long k = 0; k < frames; ++k) {
      const sorter::exchange::Frame frame = stream.next(k, static_cast<double>(k) / frame_rate);
      const std::string text = sorter::exchange::format_frame(frame);
      const auto parse_start = Clock::now();
      const sorter::exchange::Frame parsed = sorter::exchange::parse_frame(text, "bench");
      const double parse_time = seconds_since(parse_start);
      const double cpu_start = thread_cpu_seconds();
      const auto start = Clock::now();
      const FrameResult& result = tracker.process(parsed);
      const double elapsed = seconds_since(start);
      const double cpu_elapsed = thread_cpu_seconds() - cpu_start;
      if (k < warm_up) continue;
      times.push_back(elapsed);
      cpu_times.push_back(cpu_elapsed);
      parse_times.push_back(parse_time);
      predictions += static_cast<long>(result.predictions.size());
      largest_cluster = std::max(largest_cluster, tracker.association().largest_cluster());
      mean_count += static_cast<double>(frame.detections.size());
    }
    mean_count /= static_cast<double>(times.size());
    std::printf("%5s %9.0f | %9.3f %9.3f %9.3f %9.3f | %9.3f %9.3f %9.3f | %9.3f %11ld %8d\n",
                motion_model_name(kind), mean_count,
                percentile(times, 0.5) * 1e3, percentile(times, 0.9) * 1e3, percentile(times, 0.99) * 1e3,
                percentile(times, 1.0) * 1e3, percentile(cpu_times, 0.5) * 1e3, percentile(cpu_times, 0.99) * 1e3,
                percentile(cpu_times, 1.0) * 1e3, percentile(parse_times, 0.5) * 1e3, predictions, largest_cluster);
    std::fflush(stdout);
  }
  return 0;
}

// The streams of run_frames written as recordings (one frame file each, as sorter/camera
// writes them), then replayed through run_replay: what `sorter-tracker replay` costs per frame,
// reading (from the page cache: the files were just written), parsing and CSVs included.
int run_replay_frames(double seconds, const std::vector<int>& counts) {
  const double frame_rate = 200.0;
  const fs::path scratch = fs::temp_directory_path() / fs::unique_path("sorter-bench-replay-%%%%-%%%%");
  std::printf("# sorter-tracker replay of a recorded steady stream, 200 Hz, %.1f s; CPU of run_replay\n", seconds);
  std::printf("%5s %9s %7s | %9s %12s %12s | %9s %12s\n", "model", "in_window", "frames", "cpu_s", "frames/cpu_s",
              "cpu_ms/frame", "wall_s", "frames/wall_s");
  const MotionModelKind models[] = {MotionModelKind::constant_velocity, MotionModelKind::interacting_multiple_model};
  for (const int n : counts) {
    const fs::path recording = scratch / ("frames-" + std::to_string(n));
    fs::create_directories(recording);
    SteadyStream stream(n, 42);
    const long frames = static_cast<long>(seconds * frame_rate);
    long detections = 0;
    for (long k = 0; k < frames; ++k) {
      const sorter::exchange::Frame frame = stream.next(k, static_cast<double>(k) / frame_rate);
      detections += static_cast<long>(frame.detections.size());
      std::ofstream out((recording / sorter::exchange::frame_file_name(k)).string(), std::ios::binary);
      out << sorter::exchange::format_frame(frame);
      if (!out) throw std::runtime_error("cannot write the recording in " + recording.string());
    }
    for (const MotionModelKind kind : models) {
      DaemonOptions options;
      options.mode = Mode::replay;
      options.directory = recording.string();
      options.tracker = bench_scene();
      options.tracker.motion.kind = kind;
      options.predictions_path = (scratch / "predictions.csv").string();
      options.commands_path = (scratch / "commands.csv").string();
      const double cpu_start = process_cpu_seconds();
      const auto start = Clock::now();
      const RunSummary summary = run_replay(options);
      const double cpu = process_cpu_seconds() - cpu_start;
      const double wall = seconds_since(start);
      std::printf("%5s %9.0f %7ld | %9.3f %12.0f %12.4f | %9.3f %12.0f\n", motion_model_name(kind),
                  static_cast<double>(detections) / static_cast<double>(frames), summary.frames, cpu,
                  static_cast<double>(summary.frames) / cpu, 1e3 * cpu / static_cast<double>(summary.frames), wall,
                  static_cast<double>(summary.frames) / wall);
      std::fflush(stdout);
    }
    fs::remove_all(recording);
  }
  fs::remove_all(scratch);
  return 0;
}

// N detections moving along the belt at 1.1 m/s: all at one point, or spread uniformly over
// the window (-0.1 .. -0.02 m at the first frame, so none leaves it during the run).
std::vector<sorter::exchange::Detection> moving_detections(const std::vector<std::pair<double, double>>& start,
                                                           double t) {
  std::vector<sorter::exchange::Detection> detections;
  for (const auto& [x, y] : start) detections.push_back({x + 1.1 * t, y, 1, 0.0, 0.0});
  return detections;
}

int run_coincident(int n) {
  const double frame_rate = 200.0;
  const int frames = 20;
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> x(-0.1, -0.02), y(-0.09, 0.09);
  const std::vector<std::pair<double, double>> coincident(static_cast<std::size_t>(n), {-0.08, 0.01});
  std::vector<std::pair<double, double>> spread(static_cast<std::size_t>(n));
  for (auto& p : spread) p = {x(rng), y(rng)};
  Tracker coincident_tracker{bench_scene()}, spread_tracker{bench_scene()};
  std::vector<double> coincident_cpu, spread_cpu;
  std::printf("# %d detections per frame, %d frames at 200 Hz, thread CPU time of Tracker::process [ms]\n", n, frames);
  std::printf("%6s | %10s %7s %8s %7s | %10s %7s %8s %7s\n", "frame", "coinc_ms", "tracks", "pairs", "cluster",
              "spread_ms", "tracks", "pairs", "cluster");
  for (long k = 0; k < frames; ++k) {
    const double t = static_cast<double>(k) / frame_rate;
    // Alternating the two scenes frame by frame lets both see the machine in the same state.
    const auto timed = [&](Tracker& tracker, const std::vector<std::pair<double, double>>& start) {
      sorter::exchange::Frame frame;
      frame.index = k;
      frame.time = t;
      frame.detections = moving_detections(start, t);
      const double cpu = thread_cpu_seconds();
      tracker.process(frame);
      return thread_cpu_seconds() - cpu;
    };
    const double c = timed(coincident_tracker, coincident);
    const double s = timed(spread_tracker, spread);
    std::printf("%6ld | %10.3f %7zu %8zu %7d | %10.3f %7zu %8zu %7d\n", k, c * 1e3, coincident_tracker.tracks().size(),
                coincident_tracker.association().gated_pairs(), coincident_tracker.association().largest_cluster(),
                s * 1e3, spread_tracker.tracks().size(), spread_tracker.association().gated_pairs(),
                spread_tracker.association().largest_cluster());
    std::fflush(stdout);
    if (k == 0) continue;  // frame 0 only gives births: no tracks to associate yet
    coincident_cpu.push_back(c);
    spread_cpu.push_back(s);
  }
  const double c = percentile(coincident_cpu, 0.5), s = percentile(spread_cpu, 0.5);
  std::printf("median over frames 1..%d: coincident %.3f ms, spread %.3f ms, ratio coincident/spread %.2f\n",
              frames - 1, c * 1e3, s * 1e3, c / s);
  return 0;
}

// Bodies on straight lines across the window at known speeds, for the tracker's extreme cases:
// where each crosses the (vertical) jets' plane of bench_scene() is known exactly, since the
// horizontal speed stays constant in free flight.
struct ExtremeCase {
  const char* name;
  int bodies_in_window;   ///< about this many bodies in the window at a time
  double speed;           ///< [m/s] along the belt
  double noise;           ///< centroid error, SD per axis [m]
  int copies;             ///< each body reported this many times, at one point
  int frame_step;         ///< every frame_step-th frame of 200 Hz is delivered
};

int run_extremes() {
  const ExtremeCase cases[] = {
      {"no body (empty frames)", 0, 1.1, 0.0, 1, 1},
      {"one body at a time", 1, 1.1, 0.0, 1, 1},
      {"200 bodies", 200, 1.1, 0.0, 1, 1},
      {"5000 bodies", 5000, 1.1, 0.0, 1, 1},
      {"200 bodies, each reported 3 times at one point", 200, 1.1, 0.0, 3, 1},
      {"a body through the window within one frame (25 m/s)", 20, 25.0, 0.0, 1, 1},
      {"every other frame dropped (100 of 200 Hz)", 200, 1.1, 0.0, 1, 2},
      {"0.3 mm camera", 200, 1.1, 3e-4, 1, 1},
      {"1 mm camera", 200, 1.1, 1e-3, 1, 1},
      {"2 mm camera", 200, 1.1, 2e-3, 1, 1},
  };
  constexpr double frame_rate = 200.0, window = 0.1, jets_x = 0.075, seconds = 2.0;
  std::printf("| case | frames | detections per frame | bodies crossing | predicted (coverage) | repeated | "
              "time error median [ms] | time error IQR [ms] | CPU per frame median / max [ms] |\n");
  std::printf("| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n");
  for (const ExtremeCase& c : cases) {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::normal_distribution<double> normal(0.0, 1.0);
    struct Body {
      double t_enter, y, vx, t_cross;
      bool predicted = false;
    };
    std::vector<Body> bodies;
    const double rate = c.bodies_in_window * c.speed / window;  // arrivals per second
    double next_arrival = 0.0;
    Tracker tracker{bench_scene()};
    std::vector<double> cpu, errors;
    std::vector<std::vector<int>> body_of_row;  // per delivered frame: which body each row shows
    long frames = 0, detections = 0, repeated = 0;
    const long steps = static_cast<long>(seconds * frame_rate);
    for (long k = 0; k < steps; ++k) {
      const double t = static_cast<double>(k) / frame_rate;
      while (rate > 0.0 && next_arrival <= t) {
        const double vx = c.speed * (1.0 - 0.05 * unit(rng));
        bodies.push_back({next_arrival, (2.0 * unit(rng) - 1.0) * 0.085, vx, next_arrival + (window + jets_x) / vx});
        next_arrival += -std::log(1.0 - unit(rng)) / rate;
      }
      if (k % c.frame_step != 0) continue;
      sorter::exchange::Frame frame;
      frame.index = frames++;
      frame.time = t;
      body_of_row.emplace_back();
      for (std::size_t i = 0; i < bodies.size(); ++i) {
        const Body& b = bodies[i];
        const double x = -window + b.vx * (t - b.t_enter);
        if (x < -window || x > 0.0) continue;
        const double ex = c.noise * normal(rng), ey = c.noise * normal(rng);
        for (int copy = 0; copy < c.copies; ++copy) {
          frame.detections.push_back({x + ex, b.y + ey, 0, 0.0, 0.0});
          body_of_row.back().push_back(static_cast<int>(i));
        }
      }
      detections += static_cast<long>(frame.detections.size());
      const double start = thread_cpu_seconds();
      const FrameResult& result = tracker.process(frame);
      cpu.push_back(thread_cpu_seconds() - start);
      for (const Prediction& p : result.predictions) {
        // The body this prediction is for: the one its track's last detection showed.
        Body& body = bodies[static_cast<std::size_t>(body_of_row[static_cast<std::size_t>(p.last_frame)]
                                                               [static_cast<std::size_t>(p.last_row)])];
        if (body.predicted) {
          ++repeated;
          continue;
        }
        body.predicted = true;
        errors.push_back(body.t_cross - p.t_bar);
      }
    }
    // Bodies that left the window while the camera looked, after the first frame.
    const double last = static_cast<double>(steps - 1) / frame_rate;
    long crossing = 0, predicted = 0;
    for (const Body& b : bodies) {
      const double t_exit = b.t_enter + window / b.vx;
      if (t_exit > last || b.t_enter < 0.0) continue;
      ++crossing;
      predicted += b.predicted ? 1 : 0;
    }
    const auto ms = [](double seconds_value) { return seconds_value * 1e3; };
    const std::string median = errors.empty() ? "-" : std::to_string(ms(percentile(errors, 0.5))).substr(0, 6);
    const std::string iqr = errors.empty() ? "-" : std::to_string(ms(percentile(errors, 0.75) - percentile(errors, 0.25))).substr(0, 6);
    std::printf("| %s | %ld | %.0f | %ld | %ld (%.3f) | %ld | %s | %s | %.3f / %.3f |\n", c.name, frames,
                static_cast<double>(detections) / static_cast<double>(frames), crossing, predicted,
                crossing ? static_cast<double>(predicted) / static_cast<double>(crossing) : 1.0, repeated,
                median.c_str(), iqr.c_str(), ms(percentile(cpu, 0.5)), ms(percentile(cpu, 1.0)));
    std::fflush(stdout);
  }
  return 0;
}

long resident_kib() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  }
  return -1;
}

int run_memory(double hours) {
  const double frame_rate = 200.0;
  const int in_window = 200;
  const fs::path scratch = fs::temp_directory_path() / fs::unique_path("sorter-bench-mem-%%%%-%%%%");
  fs::create_directories(scratch);
  SteadyStream stream(in_window, 7);
  Tracker tracker{bench_scene()};
  ResultWriter writer((scratch / "predictions.csv").string(), (scratch / "commands.csv").string());
  const long frames = static_cast<long>(hours * 3600.0 * frame_rate);
  const long report_every = static_cast<long>(600.0 * frame_rate);  // every 10 simulated minutes
  std::printf("# replay-like loop (format, parse, track, write CSVs), %d particles in the window, 200 Hz\n", in_window);
  std::printf("%10s %10s %12s %10s %12s\n", "sim_min", "frames", "predictions", "rss_kib", "wall_s");
  const auto start = Clock::now();
  long predictions = 0;
  for (long k = 0; k <= frames; ++k) {
    const sorter::exchange::Frame frame = stream.next(k, static_cast<double>(k) / frame_rate);
    const FrameResult& result =
        tracker.process(sorter::exchange::parse_frame(sorter::exchange::format_frame(frame), "bench"));
    writer.write(result);
    predictions += static_cast<long>(result.predictions.size());
    if (k % report_every == 0) {
      std::printf("%10.0f %10ld %12ld %10ld %12.1f\n", static_cast<double>(k) / frame_rate / 60.0, k, predictions,
                  resident_kib(), seconds_since(start));
      std::fflush(stdout);
    }
  }
  fs::remove_all(scratch);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string what = argc > 1 ? argv[1] : "";
  const auto number = [&](double fallback) { return argc > 2 ? std::stod(argv[2]) : fallback; };
  try {
    if (what == "assignment") return run_assignment(static_cast<int>(number(3)));
    if (what == "frames") {
      // frames [SECONDS [N]]: one stream of N particles in the window, or the four of the table.
      const std::vector<int> counts = argc > 3 ? std::vector<int>{std::stoi(argv[3])} : std::vector<int>{50, 200, 1000, 5000};
      return run_frames(number(5.0), counts);
    }
    if (what == "replay") {
      const std::vector<int> counts = argc > 3 ? std::vector<int>{std::stoi(argv[3])} : std::vector<int>{50, 200, 1000, 5000};
      return run_replay_frames(number(5.0), counts);
    }
    if (what == "memory") return run_memory(number(1.0));
    if (what == "coincident") return run_coincident(static_cast<int>(number(1000)));
    if (what == "extremes") return run_extremes();
  } catch (const std::exception& error) {
    std::cerr << "sorter-bench-tracker: " << error.what() << '\n';
    return 1;
  }
  const bool asked = what == "--help" || what == "-h";
  (asked ? std::cout : std::cerr)
      << "usage: sorter-bench-tracker assignment [REPEATS] | frames [SECONDS [N]] | replay [SECONDS [N]] | memory [HOURS] | "
         "coincident [N] | "
         "extremes\n"
         "(docs/benchmarks.md, \"Tracker\", says what each measures)\n";
  return asked ? 0 : 2;
}
