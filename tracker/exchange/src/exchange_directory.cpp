// SPDX-License-Identifier: GPL-3.0-or-later
#include "sorter/exchange/exchange_directory.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <thread>

#include <boost/filesystem/operations.hpp>

#include "sorter/exchange/text_format.h"

namespace sorter::exchange {

namespace fs = boost::filesystem;

namespace {

bool path_exists(const fs::path& p) {
  struct stat info {};
  return ::stat(p.c_str(), &info) == 0;
}

std::string system_error_text(const char* action, const fs::path& p) {
  return std::string("cannot ") + action + " " + p.string() + ": " + std::strerror(errno);
}

void write_all(int fd, std::string_view content, const fs::path& p) {
  while (!content.empty()) {
    const ssize_t n = ::write(fd, content.data(), content.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      throw ExchangeError(system_error_text("write", p));
    }
    content.remove_prefix(static_cast<std::size_t>(n));
  }
}

bool is_exchange_file(const std::string& name) {
  const auto starts_with = [&](const char* prefix) { return name.rfind(prefix, 0) == 0; };
  return starts_with("frame_") || starts_with("nozzles_") || name == ExchangeDirectory::end_marker;
}

bool is_lock(const std::string& name) {
  constexpr std::string_view suffix = ".lock";
  return name.size() >= suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// What a fresh run may already hold when the tracker starts: the DEM, if it started first, has
// published (or is publishing) frame 0 and waits for its answer.
bool is_first_frame_of_a_waiting_dem(const std::string& name) {
  const std::string first = frame_file_name(0);
  return name == first || name == first + ".lock";
}

// Polls `ready` with a period that starts short (lock-step partners answer within
// microseconds) and grows while idle (a large DEM scene takes seconds per frame).
template <class Ready>
bool poll_until(Ready ready, const ExchangeOptions& options) {
  using clock = std::chrono::steady_clock;
  const auto deadline = clock::now() + std::chrono::duration_cast<clock::duration>(options.timeout);
  auto period = options.poll_interval;
  constexpr auto longest_period = std::chrono::microseconds(5000);
  while (!ready()) {
    if (clock::now() >= deadline) return false;
    std::this_thread::sleep_for(period);
    period = std::min(longest_period, period + period / 8 + std::chrono::microseconds(1));
  }
  return true;
}

// A file's header must carry the number in its name: anything else is a stale or foreign file.
void require_frame_number(long expected, long found, const fs::path& p) {
  if (found != expected) {
    throw FormatError(p.string(), 1,
                      "expected 'frame " + std::to_string(expected) + "', found 'frame " + std::to_string(found) + "'");
  }
}

}  // namespace

ExchangeTimeout::ExchangeTimeout(const fs::path& awaited, double seconds, const std::string& hint,
                                 const std::string& cause)
    : ExchangeError("timed out after " + format_fixed(seconds, 1) + " s waiting for " + awaited.string() +
                    (cause.empty() ? std::string() : ": " + cause) +
                    (hint.empty() ? std::string() : " (" + hint + ")")),
      awaited_(awaited.string()) {}

ExchangeDirectory::ExchangeDirectory(fs::path directory, ExchangeOptions options)
    : directory_(std::move(directory)), options_(options) {
  if (!(options_.timeout.count() > 0.0)) throw std::invalid_argument("exchange timeout must be positive");
}

void ExchangeDirectory::publish(const std::string& name, std::string_view content) const {
  const fs::path lock = file(name + ".lock");
  const fs::path target = file(name);
  const int lock_fd = ::open(lock.c_str(), O_CREAT | O_EXCL | O_WRONLY | O_CLOEXEC, 0644);
  if (lock_fd < 0) {
    if (errno == EEXIST) throw ExchangeError(lock.string() + " already exists: another writer is using this directory");
    throw ExchangeError(system_error_text("create", lock) + " (is the exchange directory writable?)");
  }
  ::close(lock_fd);

  const int fd = ::open(target.c_str(), O_CREAT | O_EXCL | O_WRONLY | O_CLOEXEC, 0644);
  if (fd < 0) {
    const std::string message = errno == EEXIST ? target.string() + " already exists: exchange files are never rewritten"
                                                : system_error_text("create", target);
    ::unlink(lock.c_str());
    throw ExchangeError(message);
  }
  try {
    write_all(fd, content, target);
  } catch (...) {
    ::close(fd);
    throw;  // the lock stays: a reader never sees the half-written file as published
  }
  if (::close(fd) != 0) throw ExchangeError(system_error_text("close", target));
  if (::unlink(lock.c_str()) != 0) throw ExchangeError(system_error_text("remove", lock));
}

bool ExchangeDirectory::is_published(const std::string& name) const {
  // Order matters: the writer creates the lock before the file and removes it after closing.
  return path_exists(file(name)) && !path_exists(file(name + ".lock"));
}

// One open, fstat and read straight into a string of the file's size (no stream buffers: a
// replay reads thousands of small files); a file that grows meanwhile is read to its end.
std::string ExchangeDirectory::read_file(const std::string& name) const {
  const fs::path path = file(name);
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw ExchangeError(system_error_text("read", path));
  struct stat info {};
  std::string content(::fstat(fd, &info) == 0 && info.st_size > 0 ? static_cast<std::size_t>(info.st_size) + 1 : 4096,
                      '\0');
  std::size_t size = 0;
  for (;;) {
    if (size == content.size()) content.resize(2 * content.size());
    const ssize_t got = ::read(fd, &content[size], content.size() - size);
    if (got > 0) {
      size += static_cast<std::size_t>(got);
    } else if (got == 0) {
      break;
    } else if (errno != EINTR) {
      const std::string error = system_error_text("read", path);
      ::close(fd);
      throw ExchangeError(error);
    }
  }
  ::close(fd);
  content.resize(size);
  return content;
}

std::string ExchangeDirectory::held_lock(const std::string& name) const {
  const fs::path lock = file(name + ".lock");
  struct stat info {};
  if (::stat(lock.c_str(), &info) != 0) return {};
  const double age = std::difftime(std::time(nullptr), info.st_mtime);
  return "its lock " + lock.string() + " has been held for " + format_fixed(std::max(age, 0.0), 1) +
         " s (a writer that stopped half-way leaves its lock behind)";
}

std::string ExchangeDirectory::wait_and_read(const std::string& name, const std::string& hint) const {
  if (!poll_until([&] { return is_published(name); }, options_)) {
    throw ExchangeTimeout(file(name), options_.timeout.count(), hint, held_lock(name));
  }
  return read_file(name);
}

void ExchangeDirectory::prepare_for_new_run() const {
  boost::system::error_code error;
  fs::create_directories(directory_, error);
  if (error) throw ExchangeError("cannot create exchange directory " + directory_.string() + ": " + error.message());
  if (::access(directory_.c_str(), W_OK | X_OK) != 0) {
    throw ExchangeError(system_error_text("write into exchange directory", directory_));
  }
  for (const fs::directory_entry& entry : fs::directory_iterator(directory_)) {
    const std::string name = entry.path().filename().string();
    if (is_exchange_file(name)) {
      throw ExchangeError("exchange directory " + directory_.string() + " already holds " + name +
                          " from an earlier run: give every run a fresh directory");
    }
  }
}

void ExchangeDirectory::prepare_to_continue_recording(long next_frame) const {
  if (next_frame > 0 && !is_published(frame_file_name(next_frame - 1))) {
    throw ExchangeError(file(frame_file_name(next_frame - 1)).string() + " is missing: " + directory_.string() +
                        " is not the recording that the checkpoint continues (it had written " +
                        std::to_string(next_frame) + " frames)");
  }
  constexpr std::string_view prefix = "frame_";
  std::vector<fs::path> after_checkpoint;
  for (const fs::directory_entry& entry : fs::directory_iterator(directory_)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("nozzles_", 0) == 0) {
      throw ExchangeError(directory_.string() + " holds " + name +
                          ": a lock-step exchange cannot be continued from a checkpoint (the tracker's state is in none)");
    }
    const bool end = name == end_marker || name == std::string(end_marker) + ".lock";
    const bool frame = name.rfind(prefix.data(), 0) == 0 && name.size() > prefix.size() &&
                       std::isdigit(static_cast<unsigned char>(name[prefix.size()])) &&
                       std::stol(name.substr(prefix.size())) >= next_frame;
    if (end || frame) after_checkpoint.push_back(entry.path());
  }
  for (const fs::path& p : after_checkpoint) {
    boost::system::error_code error;
    fs::remove(p, error);
    if (error) throw ExchangeError("cannot remove " + p.string() + ", written after the checkpoint: " + error.message());
  }
}

void ExchangeDirectory::check_fresh_for_serving() const {
  boost::system::error_code missing;
  if (!fs::is_directory(directory_, missing)) return;  // the DEM creates it
  std::vector<std::string> stale;
  for (const fs::directory_entry& entry : fs::directory_iterator(directory_)) {
    const std::string name = entry.path().filename().string();
    if ((is_exchange_file(name) || is_lock(name)) && !is_first_frame_of_a_waiting_dem(name)) stale.push_back(name);
  }
  if (stale.empty()) return;
  std::sort(stale.begin(), stale.end());  // the same file named whatever the directory's order
  throw ExchangeError("exchange directory " + directory_.string() + " already holds " + stale.front() +
                      (stale.size() > 1 ? " (and " + std::to_string(stale.size() - 1) + " more)" : std::string()) +
                      " from an earlier run: give every run a fresh directory");
}

void ExchangeDirectory::write_frame(const Frame& frame) const {
  publish(frame_file_name(frame.index), format_frame(frame));
}

NozzleCommands ExchangeDirectory::wait_nozzle_commands(long frame) const {
  const std::string name = nozzle_file_name(frame);
  const std::string text = wait_and_read(name, "is sorter-tracker serve running on " + directory_.string() + "?");
  NozzleCommands commands = parse_nozzle_commands(text, file(name).string(), options_.valve_count);
  require_frame_number(frame, commands.frame, file(name));
  return commands;
}

void ExchangeDirectory::write_end() const { publish(end_marker, "end\n"); }

std::optional<Frame> ExchangeDirectory::wait_frame_or_end(long frame) const {
  const std::string name = frame_file_name(frame);
  bool ended = false;
  const bool ready = poll_until(
      [&] {
        if (is_published(name)) return true;
        // The DEM publishes the end only after its last frame was answered.
        ended = is_published(end_marker) && !is_published(name);
        return ended;
      },
      options_);
  if (!ready) {
    const std::string frame_lock = held_lock(name);
    throw ExchangeTimeout(file(name), options_.timeout.count(), "is the DEM still running?",
                          frame_lock.empty() ? held_lock(end_marker) : frame_lock);
  }
  if (ended) return std::nullopt;
  return read_frame(frame);
}

Frame ExchangeDirectory::read_frame(long frame) const {
  const std::string name = frame_file_name(frame);
  Frame result = parse_frame(read_file(name), file(name).string());
  require_frame_number(frame, result.index, file(name));
  return result;
}

std::vector<long> ExchangeDirectory::published_frames() const {
  if (!fs::is_directory(directory_)) throw ExchangeError(directory_.string() + " is not a directory");
  constexpr std::string_view prefix = "frame_", suffix = ".txt";
  std::vector<long> frames;
  for (const fs::directory_entry& entry : fs::directory_iterator(directory_)) {
    const std::string name = entry.path().filename().string();
    if (name.size() <= prefix.size() + suffix.size() || name.compare(0, prefix.size(), prefix) != 0 ||
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0) {
      continue;
    }
    const std::string digits = name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
    if (!std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; })) continue;
    if (!is_published(name)) throw ExchangeError(file(name + ".lock").string() + " exists: the frame is still being written");
    frames.push_back(std::stol(digits));
  }
  std::sort(frames.begin(), frames.end());
  return frames;
}

void ExchangeDirectory::write_nozzle_commands(const NozzleCommands& commands) const {
  publish(nozzle_file_name(commands.frame), format_nozzle_commands(commands));
}

}  // namespace sorter::exchange
