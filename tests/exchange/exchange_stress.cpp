// SPDX-License-Identifier: GPL-3.0-or-later
// Stress test of the coupling protocol: a DEM-side process and a tracker-side process pass
// N frames in lock-step through one exchange directory. Frame sizes vary (0 to 499 lines) so
// that a reader polling during a write would catch half-written files if the lock rule failed.
// Every frame and every answer is compared with what the other side must have written.
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <boost/filesystem.hpp>

#include "sorter/exchange/exchange_directory.h"

namespace fs = boost::filesystem;
using namespace sorter::exchange;

namespace {

Frame expected_frame(long k) {
  Frame f;
  f.index = k;
  f.time = 0.25 + static_cast<double>(k) / 200.0;
  const long count = (k * 7919) % 500;
  for (long row = 0; row < count; ++row) {
    f.detections.push_back({-0.1 + 1e-4 * static_cast<double>(row), 0.09 - 3e-5 * static_cast<double>(k % 1000),
                            static_cast<int>((row + k) % 2)});
  }
  // What a reader can get back is the text form: compare against that, exactly.
  return parse_frame(format_frame(f), "expected");
}

bool same(const Frame& a, const Frame& b) {
  if (a.index != b.index || a.time != b.time || a.detections.size() != b.detections.size()) return false;
  for (std::size_t i = 0; i < a.detections.size(); ++i) {
    const Detection& p = a.detections[i];
    const Detection& q = b.detections[i];
    if (p.x != q.x || p.y != q.y || p.color != q.color) return false;
  }
  return true;
}

NozzleCommands answer_for(const Frame& f) {
  NozzleCommands c;
  c.frame = f.index;
  c.commands.push_back({static_cast<int>(f.index % 16), f.time, f.time + 1e-6 * static_cast<double>(f.detections.size())});
  return parse_nozzle_commands(format_nozzle_commands(c), "expected");
}

int run_tracker_side(const fs::path& dir) {
  const ExchangeDirectory exchange(dir);
  long received = 0;
  long bad = 0;
  while (const auto frame = exchange.wait_frame_or_end(received)) {
    if (!same(*frame, expected_frame(received))) ++bad;
    exchange.write_nozzle_commands(answer_for(*frame));
    ++received;
  }
  std::printf("tracker side: %ld frames received, %ld differing from what was written\n", received, bad);
  return bad == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  const long frames = argc > 1 ? std::atol(argv[1]) : 10000;
  const fs::path dir = fs::temp_directory_path() / fs::unique_path("sorter-stress-%%%%-%%%%");
  const ExchangeDirectory exchange(dir);
  exchange.prepare_for_new_run();

  const pid_t child = fork();
  if (child < 0) {
    std::perror("fork");
    return 2;
  }
  if (child == 0) {
    int status = 2;
    try {
      status = run_tracker_side(dir);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "tracker side: %s\n", e.what());
    }
    std::fflush(stdout);
    _exit(status);
  }

  long bad_answers = 0;
  int status = 0;
  const auto start = std::chrono::steady_clock::now();
  try {
    for (long k = 0; k < frames; ++k) {
      const Frame f = expected_frame(k);
      exchange.write_frame(f);
      const NozzleCommands got = exchange.wait_nozzle_commands(k);
      const NozzleCommands want = answer_for(f);
      if (got.commands.size() != 1 || got.commands[0].valve != want.commands[0].valve ||
          got.commands[0].t_open != want.commands[0].t_open || got.commands[0].t_close != want.commands[0].t_close) {
        ++bad_answers;
      }
    }
    exchange.write_end();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "DEM side: %s\n", e.what());
    status = 1;
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  int child_status = 0;
  waitpid(child, &child_status, 0);
  const bool child_ok = WIFEXITED(child_status) && WEXITSTATUS(child_status) == 0;

  std::printf("%ld frames in %.2f s: %.0f frames per second (round trips)\n", frames, seconds,
              static_cast<double>(frames) / seconds);
  std::printf("torn or wrong reads: DEM side %ld, tracker side %s\n", bad_answers, child_ok ? "0" : "see above");
  fs::remove_all(dir);
  return status == 0 && bad_answers == 0 && child_ok ? 0 : 1;
}
