// SPDX-License-Identifier: GPL-3.0-or-later
// The value of a scene setting that nobody gave: the scene's geometry has no default in the
// tracker (scripts/make-geometry writes it into tracker.args), and NaN fails every check.
#pragma once

#include <limits>

namespace sorter::tracking {

inline constexpr double unset = std::numeric_limits<double>::quiet_NaN();

}  // namespace sorter::tracking
