// SPDX-License-Identifier: GPL-3.0-or-later
#include "sorter_styles.h"

#include "modify.h"

// The generated header lists src/fix_sorter_*.h; first for the class declarations, then with
// FIX_CLASS for their FixStyle(name, Class) lines, as LAMMPS does with style_fix.h.
#include "style_sorter_fix.h"

#include <map>
#include <utility>

namespace LAMMPS_NS {

namespace {

using FixCreator = Fix *(*)(LAMMPS *, int, char **);
using FixMap = std::map<std::string, FixCreator>;
using FixMapMember = FixMap *Modify::*;

// Modify::fix_map is private. Access checks do not apply to the template arguments of an explicit
// instantiation ([temp.explicit]), so instantiating FixMapAccess with &Modify::fix_map hands the
// member pointer to fix_map_member(). A library whose fix_map has another type fails to compile here.
FixMapMember fix_map_member();

template <FixMapMember Member>
struct FixMapAccess {
  friend FixMapMember fix_map_member() { return Member; }
};

template struct FixMapAccess<&Modify::fix_map>;

template <typename T>
Fix *create_fix(LAMMPS *lmp, int narg, char **arg) {
  return new T(lmp, narg, arg);
}

const std::vector<std::pair<std::string, FixCreator>> &style_table() {
  static const std::vector<std::pair<std::string, FixCreator>> table = {
#define FIX_CLASS
#define FixStyle(key, Class) {#key, &create_fix<Class>},
#include "style_sorter_fix.h"
#undef FixStyle
#undef FIX_CLASS
  };
  return table;
}

}  // namespace

std::vector<std::string> sorter_fix_styles() {
  std::vector<std::string> names;
  for (const auto &entry : style_table()) names.push_back(entry.first);
  return names;
}

void register_sorter_styles(Modify &modify) {
  FixMap &fix_map = *(modify.*fix_map_member());
  for (const auto &entry : style_table()) fix_map[entry.first] = entry.second;
}

bool sorter_styles_registered(Modify &modify) {
  FixMap &fix_map = *(modify.*fix_map_member());
  for (const auto &entry : style_table()) {
    const auto it = fix_map.find(entry.first);
    if (it == fix_map.end() || it->second != entry.second) return false;
  }
  return true;
}

}  // namespace LAMMPS_NS
