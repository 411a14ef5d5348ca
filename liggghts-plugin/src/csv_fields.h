// SPDX-License-Identifier: GPL-3.0-or-later
// What every reader of the sorter's CSV records does with a line: skip a comment, split it into
// fields and read a field as a finite number. The readers form their own messages (file, line,
// column).
#ifndef LMP_SORTER_CSV_FIELDS_H
#define LMP_SORTER_CSV_FIELDS_H

#include <string>
#include <vector>

namespace LAMMPS_NS {

// A line that starts with '#': a comment, such as the marker of a record that ended early
// (RootCsvFile::mark_ended_early). Readers skip it as they skip blank lines.
bool is_comment_line(const std::string &line);

// The comma-separated fields of `line`; a trailing comma makes a last empty field.
std::vector<std::string> split_csv_line(const std::string &line);

// `text` as a finite number (all of it), or false.
bool parse_finite(const std::string &text, double &value);

}  // namespace LAMMPS_NS

#endif
