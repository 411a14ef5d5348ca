// SPDX-License-Identifier: GPL-3.0-or-later
// The two things every reader of the sorter's CSV records does with a line: split it into fields
// and read a field as a finite number. The readers form their own messages (file, line, column).
#ifndef LMP_SORTER_CSV_FIELDS_H
#define LMP_SORTER_CSV_FIELDS_H

#include <string>
#include <vector>

namespace LAMMPS_NS {

// The comma-separated fields of `line`; a trailing comma makes a last empty field.
std::vector<std::string> split_csv_line(const std::string &line);

// `text` as a finite number (all of it), or false.
bool parse_finite(const std::string &text, double &value);

}  // namespace LAMMPS_NS

#endif
