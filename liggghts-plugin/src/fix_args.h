// SPDX-License-Identifier: GPL-3.0-or-later
// Keyword parsing for the sorter fix styles: every error names the fix style, the keyword and the
// word that was given, and says what was expected.
#ifndef LMP_SORTER_FIX_ARGS_H
#define LMP_SORTER_FIX_ARGS_H

#include <string>

#include "centroid_error.h"

namespace LAMMPS_NS {

class LAMMPS;

class FixArgs {
 public:
  FixArgs(LAMMPS *lmp, const char *style, int narg, char **arg) : lmp_(lmp), style_(style), narg_(narg), arg_(arg) {}

  int size() const { return narg_; }
  const char *word(int i) const { return arg_[i]; }
  bool is(int i, const char *keyword) const;

  // arg[i] as a finite number / an integer; `what` names the keyword or argument for the error.
  double number(int i, const char *what) const;
  long integer(int i, const char *what) const;
  // arg[i] exists (else: "`what` expects `expected`, got nothing").
  void require(int i, const char *what, const char *expected) const;
  // arg[i] as a word such as a file name or fix ID (it must exist).
  std::string text(int i, const char *what, const char *expected) const;
  // arg[i] as a number of time steps >= 1.
  int steps(int i, const char *what) const;
  // arg[i], arg[i + 1] as the values of keyword `noise SD SEED` (a camera's centroid error).
  sorter::camera::CentroidError centroid_error(int i) const;

  [[noreturn]] void fail(const char *message) const;
  [[noreturn]] void unknown_keyword(int i) const;

  // true if arg[i] is a number (for lists of values that end at the next keyword).
  static bool is_number(const char *word);

 private:
  LAMMPS *lmp_;
  const char *style_;
  int narg_;
  char **arg_;
};

}  // namespace LAMMPS_NS

#endif
