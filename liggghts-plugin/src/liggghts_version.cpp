// SPDX-License-Identifier: GPL-3.0-or-later
#include "liggghts_version.h"

#include <regex>

namespace LAMMPS_NS {

std::string library_file_version(const std::string &path) {
  static const std::regex versioned(R"(libliggghts\.so\.([0-9]+\.[0-9]+\.[0-9]+)$)");
  std::smatch match;
  return std::regex_search(path, match, versioned) ? match[1].str() : std::string();
}

std::string version_text_version(const std::string &text) {
  static const std::regex version(R"(LIGGGHTS[-A-Za-z]*\s+([0-9]+\.[0-9]+\.[0-9]+)\b)");
  std::smatch match;
  return std::regex_search(text, match, version) ? match[1].str() : std::string();
}

std::string version_mismatch_message(const std::string &found, const std::string &expected,
                                     const std::string &where) {
  if (found == expected) return "";
  const std::string what = found.empty() ? "a LIGGGHTS library of unknown version" : "LIGGGHTS " + found;
  return "sorter-liggghts was built for LIGGGHTS " + expected + " but runs with " + what + " (" + where +
         "). Its fix styles depend on the library's class layout: rebuild the project against the "
         "installed libliggghts-dev (scripts/setup), or install LIGGGHTS " + expected + ".";
}

}  // namespace LAMMPS_NS
