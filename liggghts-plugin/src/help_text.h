// SPDX-License-Identifier: GPL-3.0-or-later
// `sorter-liggghts -h`: LIGGGHTS' own help text with the sorter's styles added to its fix styles.
#ifndef LMP_SORTER_HELP_TEXT_H
#define LMP_SORTER_HELP_TEXT_H

#include <string>
#include <vector>

namespace LAMMPS_NS {

// Appends `styles` to the "* Fix styles" list of LIGGGHTS' help text, in its column layout
// (32, 64 or 128 characters per name, lines of at most 160). Throws std::runtime_error if the
// text has no fix style list.
std::string add_fix_styles_to_help(const std::string &help, const std::vector<std::string> &styles);

}  // namespace LAMMPS_NS

#endif
