// SPDX-License-Identifier: GPL-3.0-or-later
#include <catch2/catch.hpp>

#include <chrono>
#include <ctime>
#include <fstream>
#include <thread>

#include <boost/filesystem.hpp>

#include "sorter/exchange/exchange_directory.h"
#include "sorter/exchange/text_format.h"

using namespace sorter::exchange;
namespace fs = boost::filesystem;
using Catch::Matchers::Contains;

namespace {

struct TemporaryDirectory {
  fs::path path = fs::temp_directory_path() / fs::unique_path("sorter-exchange-%%%%-%%%%");
  TemporaryDirectory() { fs::create_directories(path); }
  ~TemporaryDirectory() { fs::remove_all(path); }
};

void touch(const fs::path& p, const std::string& content = "") { std::ofstream(p.string()) << content; }

ExchangeOptions quick(double seconds) {
  ExchangeOptions options;
  options.timeout = std::chrono::duration<double>(seconds);
  return options;
}

}  // namespace

TEST_CASE("publish follows the lock rule and never rewrites", "[exchange]") {
  TemporaryDirectory d;
  const ExchangeDirectory x(d.path);
  CHECK_FALSE(x.is_published("a"));
  x.publish("a", "hello\n");
  CHECK(x.is_published("a"));
  CHECK_FALSE(fs::exists(d.path / "a.lock"));
  CHECK(x.wait_and_read("a", "") == "hello\n");
  CHECK_THROWS_WITH(x.publish("a", "again"), Contains("never rewritten"));
  CHECK_FALSE(fs::exists(d.path / "a.lock"));  // a refused publish leaves no lock behind
}

TEST_CASE("a file whose lock still exists is not published", "[exchange]") {
  TemporaryDirectory d;
  const ExchangeDirectory x(d.path, quick(0.05));
  touch(d.path / "b.lock");
  touch(d.path / "b", "half wri");
  CHECK_FALSE(x.is_published("b"));
  CHECK_THROWS_AS(x.wait_and_read("b", ""), ExchangeTimeout);
  CHECK_THROWS_WITH(x.publish("b", "x"), Contains("another writer"));
}

TEST_CASE("waiting gives up after the timeout naming the file and a hint", "[exchange]") {
  TemporaryDirectory d;
  const ExchangeDirectory x(d.path, quick(0.1));
  const auto start = std::chrono::steady_clock::now();
  try {
    x.wait_nozzle_commands(3);
    FAIL("no timeout");
  } catch (const ExchangeTimeout& e) {
    CHECK(e.awaited() == (d.path / "nozzles_00000003.txt").string());
    CHECK_THAT(e.what(), Contains("nozzles_00000003.txt"));
    CHECK_THAT(e.what(), Contains("sorter-tracker serve"));
    CHECK_THAT(e.what(), Contains("after 0.1 s"));
  }
  const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  CHECK(waited >= 0.1);
  CHECK(waited < 1.0);
}

TEST_CASE("a wait returns as soon as the other side publishes", "[exchange]") {
  TemporaryDirectory d;
  const ExchangeDirectory x(d.path, quick(5.0));
  std::thread writer([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
    NozzleCommands c;
    c.frame = 0;
    c.commands = {{15, 0.1, 0.2}};
    x.write_nozzle_commands(c);
  });
  const NozzleCommands c = x.wait_nozzle_commands(0);
  writer.join();
  REQUIRE(c.commands.size() == 1);
  CHECK(c.commands[0].valve == 15);
}

TEST_CASE("the tracker side sees frames in order and then the end", "[exchange]") {
  TemporaryDirectory d;
  const ExchangeDirectory x(d.path, quick(1.0));
  Frame f;
  f.index = 0;
  f.time = 0.5;
  f.detections = {{-0.01, 0.0, 1}};
  x.write_frame(f);
  const auto first = x.wait_frame_or_end(0);
  REQUIRE(first.has_value());
  CHECK(first->time == 0.5);
  x.write_end();
  CHECK_FALSE(x.wait_frame_or_end(1).has_value());
}

TEST_CASE("a file whose header disagrees with its name is refused", "[exchange][errors]") {
  TemporaryDirectory d;
  const ExchangeDirectory x(d.path, quick(1.0));
  x.publish(nozzle_file_name(4), "frame 5\ncount 0\n");
  CHECK_THROWS_WITH(x.wait_nozzle_commands(4), Contains("nozzles_00000004.txt:1: expected 'frame 4'"));
  x.publish(nozzle_file_name(6), "frame 6\ncount 1\n16 0 1\n");
  CHECK_THROWS_AS(x.wait_nozzle_commands(6), FormatError);
}

TEST_CASE("a new run refuses a directory that already holds exchange files", "[exchange][errors]") {
  TemporaryDirectory d;
  const ExchangeDirectory fresh(d.path / "new" / "nested");
  CHECK_NOTHROW(fresh.prepare_for_new_run());
  CHECK(fs::is_directory(d.path / "new" / "nested"));

  touch(d.path / "notes.txt");
  const ExchangeDirectory x(d.path);
  CHECK_NOTHROW(x.prepare_for_new_run());
  touch(d.path / "frame_00000000.txt");
  CHECK_THROWS_WITH(x.prepare_for_new_run(), Contains("already holds frame_00000000.txt"));
}

TEST_CASE("the tracker refuses a directory of an earlier run, but not a DEM's first frame", "[exchange][errors]") {
  for (const char* stale : {"frame_00000001.txt", "frame_00000000.txt.old", "nozzles_00000000.txt", "end", "end.lock",
                            "nozzles_00000003.txt.lock", "frame_00000005.txt.lock", "results.lock"}) {
    TemporaryDirectory d;
    touch(d.path / "frame_00000000.txt");
    touch(d.path / stale);
    INFO(stale);
    CHECK_THROWS_WITH(ExchangeDirectory(d.path).check_fresh_for_serving(),
                      Contains(d.path.string() + " already holds " + stale) &&
                          Contains("give every run a fresh directory"));
  }
  TemporaryDirectory d;
  CHECK_NOTHROW(ExchangeDirectory(d.path / "not-yet").check_fresh_for_serving());  // the DEM creates it
  const ExchangeDirectory x(d.path);
  touch(d.path / "notes.txt");
  CHECK_NOTHROW(x.check_fresh_for_serving());
  // A DEM that started first publishes frame 0 and waits: that is a fresh run.
  touch(d.path / "frame_00000000.txt.lock");
  CHECK_NOTHROW(x.check_fresh_for_serving());
  touch(d.path / "frame_00000000.txt");
  CHECK_NOTHROW(x.check_fresh_for_serving());
}

TEST_CASE("a timeout while the awaited file's lock exists says how long it has been held", "[exchange][errors]") {
  TemporaryDirectory d;
  const ExchangeDirectory x(d.path, quick(0.1));
  touch(d.path / "frame_00000000.txt.lock");
  fs::last_write_time(d.path / "frame_00000000.txt.lock", std::time(nullptr) - 100);
  CHECK_THROWS_WITH(x.wait_frame_or_end(0),
                    Contains("frame_00000000.txt.lock has been held for 10") && Contains("stopped half-way"));
  touch(d.path / "nozzles_00000000.txt.lock");
  CHECK_THROWS_WITH(x.wait_nozzle_commands(0), Contains("nozzles_00000000.txt.lock has been held for"));
  touch(d.path / "end.lock");
  CHECK_THROWS_WITH(x.wait_frame_or_end(1), Contains("end.lock has been held for"));
  CHECK_THROWS_WITH(x.wait_frame_or_end(2), Contains("end.lock") && Contains("is the DEM still running?"));
}

TEST_CASE("an exchange directory that cannot be created is a clear error", "[exchange][errors]") {
  TemporaryDirectory d;
  touch(d.path / "plain-file");
  const ExchangeDirectory x(d.path / "plain-file" / "exchange");
  CHECK_THROWS_WITH(x.prepare_for_new_run(), Contains("cannot create exchange directory"));
  CHECK_THROWS_WITH(x.publish("frame_00000000.txt", "x"), Contains("cannot create"));
}

TEST_CASE("a recorded run lists its frames in order and reads them checked", "[exchange]") {
  TemporaryDirectory d;
  const ExchangeDirectory x(d.path);
  for (long k : {2L, 0L, 10L, 1L}) {
    Frame f;
    f.index = k;
    f.time = 0.005 * static_cast<double>(k);
    x.write_frame(f);
  }
  x.write_nozzle_commands(NozzleCommands{0, {}});
  touch(d.path / "frame_notes.txt");
  CHECK(x.published_frames() == std::vector<long>{0, 1, 2, 10});
  CHECK(x.read_frame(10).time == 0.05);

  touch(d.path / "frame_00000011.txt.lock");
  touch(d.path / "frame_00000011.txt");
  CHECK_THROWS_WITH(x.published_frames(), Contains("frame_00000011.txt.lock exists"));
  CHECK_THROWS_WITH(ExchangeDirectory(d.path / "none").published_frames(), Contains("is not a directory"));
}

TEST_CASE("a recording continued from a checkpoint loses what was written after it", "[exchange]") {
  TemporaryDirectory d;
  const ExchangeDirectory x(d.path);
  for (long k = 0; k < 6; ++k) {
    Frame f;
    f.index = k;
    f.time = 0.005 * static_cast<double>(k);
    x.write_frame(f);
  }
  touch(d.path / "frame_00000006.txt.lock");  // killed while writing frame 6
  x.write_end();
  touch(d.path / "frame_notes.txt");

  x.prepare_to_continue_recording(4);  // the checkpoint came after frame 3
  CHECK(x.published_frames() == std::vector<long>{0, 1, 2, 3});
  CHECK_FALSE(fs::exists(d.path / "frame_00000006.txt.lock"));
  CHECK_FALSE(fs::exists(d.path / ExchangeDirectory::end_marker));
  CHECK(fs::exists(d.path / "frame_notes.txt"));  // not an exchange file
  Frame next;
  next.index = 4;
  next.time = 0.02;
  CHECK_NOTHROW(x.write_frame(next));

  CHECK_THROWS_WITH(x.prepare_to_continue_recording(9), Contains("frame_00000008.txt is missing") &&
                                                            Contains("not the recording that the checkpoint continues"));
  x.write_nozzle_commands(NozzleCommands{0, {}});
  CHECK_THROWS_WITH(x.prepare_to_continue_recording(5), Contains("a lock-step exchange cannot be continued"));
}
