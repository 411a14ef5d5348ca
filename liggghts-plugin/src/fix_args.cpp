// SPDX-License-Identifier: GPL-3.0-or-later
#include "fix_args.h"

#include "error.h"
#include "lammps.h"

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>

namespace LAMMPS_NS {

bool FixArgs::is(int i, const char *keyword) const { return i < narg_ && std::strcmp(arg_[i], keyword) == 0; }

bool FixArgs::is_number(const char *word) {
  char *end = nullptr;
  errno = 0;
  const double value = std::strtod(word, &end);
  return end != word && *end == '\0' && errno == 0 && std::isfinite(value);
}

void FixArgs::require(int i, const char *what, const char *expected) const {
  if (i < narg_) return;
  fail((std::string(what) + " expects " + expected + ", got nothing").c_str());
}

std::string FixArgs::text(int i, const char *what, const char *expected) const {
  require(i, what, expected);
  return arg_[i];
}

int FixArgs::steps(int i, const char *what) const {
  const long value = integer(i, what);
  if (value < 1 || value > 1000000000L) fail((std::string(what) + " expects a number of steps >= 1").c_str());
  return static_cast<int>(value);
}

sorter::camera::CentroidError FixArgs::centroid_error(int i) const {
  const double sd = number(i, "keyword 'noise' (SD)");
  if (!(sd >= 0.0)) fail((std::string("keyword 'noise' expects an SD >= 0 [length], got '") + arg_[i] + "'").c_str());
  const long seed = integer(i + 1, "keyword 'noise' (seed)");
  if (seed <= 0) fail((std::string("keyword 'noise' expects a seed > 0, got '") + arg_[i + 1] + "'").c_str());
  return sorter::camera::CentroidError(sd, static_cast<std::uint64_t>(seed));
}

double FixArgs::number(int i, const char *what) const {
  require(i, what, "a number");
  if (!is_number(arg_[i])) fail((std::string(what) + " expects a number, got '" + arg_[i] + "'").c_str());
  return std::strtod(arg_[i], nullptr);
}

long FixArgs::integer(int i, const char *what) const {
  require(i, what, "an integer");
  char *end = nullptr;
  errno = 0;
  const long value = std::strtol(arg_[i], &end, 10);
  if (end == arg_[i] || *end != '\0' || errno != 0)
    fail((std::string(what) + " expects an integer, got '" + arg_[i] + "'").c_str());
  return value;
}

void FixArgs::fail(const char *message) const {
  const std::string text = std::string("Fix ") + style_ + ": " + message;
  lmp_->error->all(FLERR, text.c_str());
  std::abort();  // Error::all does not return
}

void FixArgs::unknown_keyword(int i) const {
  fail((std::string("unknown keyword '") + arg_[i] + "'").c_str());
}

}  // namespace LAMMPS_NS
