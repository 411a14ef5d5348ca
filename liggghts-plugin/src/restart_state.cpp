// SPDX-License-Identifier: GPL-3.0-or-later
#include "restart_state.h"

#include "comm.h"
#include "error.h"
#include "lammps.h"

#include <cmath>
#include <cstring>

namespace LAMMPS_NS {

namespace {

constexpr std::size_t kLengthBytes = sizeof(std::int64_t);

}  // namespace

StateWriter::StateWriter(const std::string &style, std::int64_t version) : bytes_(kLengthBytes, 0) {
  put(style);
  put(version);
}

void StateWriter::append(const void *data, std::size_t size) {
  const char *bytes = static_cast<const char *>(data);
  bytes_.insert(bytes_.end(), bytes, bytes + size);
  const std::int64_t length = static_cast<std::int64_t>(bytes_.size());
  std::memcpy(bytes_.data(), &length, kLengthBytes);
}

void StateWriter::put(std::int64_t value) { append(&value, sizeof value); }

void StateWriter::put(double value) { append(&value, sizeof value); }

void StateWriter::put(const std::string &text) {
  put(static_cast<std::int64_t>(text.size()));
  append(text.data(), text.size());
}

void StateWriter::put(const std::vector<double> &values) {
  put(static_cast<std::int64_t>(values.size()));
  append(values.data(), values.size() * sizeof(double));
}

void StateWriter::write(FILE *fp) const {
  const int size = static_cast<int>(bytes_.size());
  std::fwrite(&size, sizeof size, 1, fp);
  std::fwrite(bytes_.data(), 1, bytes_.size(), fp);
}

StateReader::StateReader(const char *buffer, const std::string &style, std::int64_t version)
    : buffer_(buffer), length_(kLengthBytes), style_(style) {
  std::int64_t length = 0;
  std::memcpy(&length, buffer, kLengthBytes);
  at_ = kLengthBytes;
  // The head must at least hold the style's name and the version.
  if (length < static_cast<std::int64_t>(kLengthBytes + 3 * sizeof(std::int64_t)) || length > (std::int64_t{1} << 40))
    throw DamagedState{"its length " + std::to_string(length) + " B is not that of a state"};
  length_ = static_cast<std::size_t>(length);
  const std::string found = text();
  if (found != style) throw DamagedState{"it is the state of " + found + ", not of " + style};
  const std::int64_t found_version = integer();
  if (found_version != version)
    throw DamagedState{"its layout is version " + std::to_string(found_version) + "; this build reads version " +
                       std::to_string(version) + " (written by another version of the plugin)"};
}

void StateReader::take(void *data, std::size_t size, const char *what) {
  if (size > length_ - at_)
    throw DamagedState{std::string("it ends within ") + what + " at byte " + std::to_string(at_) + " of " +
                       std::to_string(length_)};
  std::memcpy(data, buffer_ + at_, size);
  at_ += size;
}

std::int64_t StateReader::integer() {
  std::int64_t value = 0;
  take(&value, sizeof value, "an integer");
  return value;
}

double StateReader::real() {
  double value = 0.0;
  take(&value, sizeof value, "a number");
  if (!std::isfinite(value)) throw DamagedState{"it holds a non-finite number at byte " + std::to_string(at_ - 8)};
  return value;
}

std::int64_t StateReader::count() {
  const std::int64_t n = integer();
  if (n < 0 || static_cast<std::size_t>(n) > length_ - at_)
    throw DamagedState{"a count of " + std::to_string(n) + " at byte " + std::to_string(at_ - 8) +
                       " exceeds what the rest of the state holds"};
  return n;
}

std::string StateReader::text() {
  std::string value(static_cast<std::size_t>(count()), '\0');
  take(value.data(), value.size(), "a text");
  return value;
}

std::vector<double> StateReader::reals() {
  std::vector<double> values;
  for (std::int64_t n = count(); n > 0; --n) values.push_back(real());
  return values;
}

std::vector<double> StateReader::sparse_reals() {
  std::vector<double> values;
  for (std::int64_t n = count(); n > 0; --n) {
    double value = 0.0;
    take(&value, sizeof value, "a number");
    if (std::isinf(value)) throw DamagedState{"it holds an infinite number at byte " + std::to_string(at_ - 8)};
    values.push_back(value);
  }
  return values;
}

void StateReader::finish() const {
  if (at_ != length_)
    throw DamagedState{std::to_string(length_ - at_) + " B of it are left unread: it is not the layout this build writes"};
}

void fail_damaged_state(LAMMPS *lmp, const std::string &style, const DamagedState &damage) {
  lmp->error->all(FLERR, ("Fix " + style + ": the restart file's state of this fix is damaged: " + damage.what).c_str());
  throw damage;  // not reached: Error::all ends the run
}

bool continues_record(LAMMPS *lmp, const std::string &style, const char *id, const std::string &theirs,
                      const std::string &ours) {
  if (theirs == ours) return true;
  if (lmp->comm->me == 0) {
    const std::string note = "fix " + style + " " + id + ": the restart file's state belongs to the record " + theirs +
                             ", not to this fix's " + ours + ": a new record\n";
    if (lmp->screen) std::fputs(note.c_str(), lmp->screen);
    if (lmp->logfile) std::fputs(note.c_str(), lmp->logfile);
  }
  return false;
}

}  // namespace LAMMPS_NS
