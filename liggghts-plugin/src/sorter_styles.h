// SPDX-License-Identifier: GPL-3.0-or-later
// Registration of the sorter's fix styles in LIGGGHTS' style table (Modify::fix_map).
#ifndef LMP_SORTER_STYLES_H
#define LMP_SORTER_STYLES_H

#include <string>
#include <vector>

namespace LAMMPS_NS {

class Modify;

// The style names, e.g. "sorter/crossings", in the order of the generated style header.
std::vector<std::string> sorter_fix_styles();

// Adds every sorter style to the fix styles that `modify` can create; styles already there are
// replaced. Must be repeated for every new Modify (the `clear` command creates one).
void register_sorter_styles(Modify &modify);

// True if `modify` can create every sorter style.
bool sorter_styles_registered(Modify &modify);

}  // namespace LAMMPS_NS

#endif
