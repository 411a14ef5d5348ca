// SPDX-License-Identifier: GPL-3.0-or-later
// Test driver for the camera fix's lock-step (not a tracker, and not a stand-in for one in the
// product): it plays the tracker's side of the coupling protocol with the real exchange library,
// answers every frame with fixed valve commands given on the command line, checks that the DEM
// really waits (frame k+1 never appears before the answer to frame k), and logs what it saw.
//
//   camera_test_responder DIR LOG [--hold SECONDS] [--command FRAME VALVE T_OPEN T_CLOSE]...
//                                 [--malformed-at FRAME]
//
// LOG gets one line per frame, "FRAME TIME COUNT", and a last line "end FRAMES" (or
// "malformed FRAME" after publishing a broken answer, which ends the driver). Exit status 0
// after the end marker, 1 if the DEM advanced before an answer, 2 on an exchange error.
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include "sorter/exchange/exchange_directory.h"

namespace exchange = sorter::exchange;

namespace {

struct Options {
  std::string directory;
  std::string log;
  double hold = 0.02;  // s the answer is held back while checking that the DEM waits
  long malformed_at = -1;
  std::vector<std::pair<long, exchange::ValveCommand>> commands;
};

[[noreturn]] void usage(const std::string& why) {
  std::cerr << "camera_test_responder: " << why
            << "\nusage: camera_test_responder DIR LOG [--hold S] [--command FRAME VALVE T_OPEN T_CLOSE]..."
               " [--malformed-at FRAME]\n";
  std::exit(64);
}

Options parse(int argc, char** argv) {
  if (argc < 3) usage("expected DIR and LOG");
  Options options;
  options.directory = argv[1];
  options.log = argv[2];
  for (int i = 3; i < argc; ++i) {
    const std::string flag = argv[i];
    const auto value = [&](int offset) -> const char* {
      if (i + offset >= argc) usage(flag + " needs more values");
      return argv[i + offset];
    };
    if (flag == "--hold") {
      options.hold = std::atof(value(1));
      i += 1;
    } else if (flag == "--malformed-at") {
      options.malformed_at = std::atol(value(1));
      i += 1;
    } else if (flag == "--command") {
      exchange::ValveCommand command;
      const long frame = std::atol(value(1));
      command.valve = std::atoi(value(2));
      command.t_open = std::atof(value(3));
      command.t_close = std::atof(value(4));
      options.commands.emplace_back(frame, command);
      i += 4;
    } else {
      usage("unknown option " + flag);
    }
  }
  return options;
}

}  // namespace

int main(int argc, char** argv) {
  const Options options = parse(argc, argv);
  exchange::ExchangeOptions timing;
  timing.timeout = std::chrono::duration<double>(30.0);
  const exchange::ExchangeDirectory directory(options.directory, timing);
  std::ofstream log(options.log);
  try {
    for (long k = 0;; ++k) {
      const std::optional<exchange::Frame> frame = directory.wait_frame_or_end(k);
      if (!frame) {
        log << "end " << k << "\n";
        return 0;
      }
      log << frame->index << ' ' << frame->time << ' ' << frame->detections.size() << "\n" << std::flush;

      // While we hold the answer back, the DEM must not publish the next frame.
      std::this_thread::sleep_for(std::chrono::duration<double>(options.hold));
      if (directory.is_published(exchange::frame_file_name(k + 1))) {
        std::cerr << "camera_test_responder: frame " << k + 1 << " appeared before frame " << k
                  << " was answered: the DEM did not wait\n";
        return 1;
      }

      if (k == options.malformed_at) {
        // A command line with two of its three columns; the DEM must stop with an error.
        directory.publish(exchange::nozzle_file_name(k), "frame " + std::to_string(k) + "\ncount 1\n5 0.1\n");
        log << "malformed " << k << "\n";
        return 0;
      }
      exchange::NozzleCommands answer;
      answer.frame = k;
      for (const auto& [at, command] : options.commands) {
        if (at == k) answer.commands.push_back(command);
      }
      directory.write_nozzle_commands(answer);
    }
  } catch (const std::exception& e) {
    std::cerr << "camera_test_responder: " << e.what() << "\n";
    return 2;
  }
}
