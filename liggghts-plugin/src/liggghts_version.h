// SPDX-License-Identifier: GPL-3.0-or-later
// The launcher's check that the LIGGGHTS library it runs with is the one it was compiled for:
// fix classes and the style-table access depend on the library's class layouts.
#ifndef LMP_SORTER_LIGGGHTS_VERSION_H
#define LMP_SORTER_LIGGGHTS_VERSION_H

#include <string>

namespace LAMMPS_NS {

// The version X.Y.Z that a library file name such as ".../libliggghts.so.3.8.0" carries, or "" if
// the name carries none (e.g. ".../libliggghts.so").
std::string library_file_version(const std::string &path);

// The version X.Y.Z in LIGGGHTS' version text (Universe::version, e.g.
// "Version LIGGGHTS-PUBLIC 3.8.0, compiled 2022-01-26 by buildd"), or "" if there is none.
std::string version_text_version(const std::string &text);

// "" if `found` (a version, "" if unknown) is compatible with `expected`, else a message for the user
// that names both and what to do. `where` says where `found` came from (a file or "the library").
std::string version_mismatch_message(const std::string &found, const std::string &expected,
                                     const std::string &where);

}  // namespace LAMMPS_NS

#endif
