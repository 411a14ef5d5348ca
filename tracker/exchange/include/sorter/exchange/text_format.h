// SPDX-License-Identifier: GPL-3.0-or-later
// Strict line-oriented reading shared by the exchange file formats: every error names the
// source and the 1-based line number and says what was expected.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace sorter::exchange {

/// A file (or text) that does not follow its format; what() reads "SOURCE:LINE: message".
class FormatError : public std::runtime_error {
public:
  FormatError(std::string source, std::size_t line, const std::string& message);
  const std::string& source() const noexcept { return source_; }
  std::size_t line() const noexcept { return line_; }

private:
  std::string source_;
  std::size_t line_;
};

/// Walks a text line by line, splitting each into whitespace-separated fields.
class LineReader {
public:
  LineReader(std::string_view text, std::string source);

  /// Reads the next line; false at the end of the text, after which line_number() is that of
  /// the missing line. Blank lines are not skipped.
  bool next();
  std::size_t line_number() const noexcept { return line_number_; }
  std::string_view line() const noexcept { return line_; }
  const std::vector<std::string_view>& fields() const noexcept { return fields_; }

  /// Fails unless only blank lines remain; `context` says after what, e.g. "after 3 lines".
  void expect_end(const std::string& context);

  /// Reads the next line and requires it to be "KEYWORD VALUE"; returns VALUE.
  std::string_view expect_keyword_line(std::string_view keyword);

  /// Fails at the current line (a count header) unless `rows` more lines fit in the rest of the
  /// text, each at least a character and its newline (2 n - 1 bytes: the last may lack it), so
  /// that no count makes a reader reserve more than the text can hold. A count that fits is
  /// left to the line-by-line checks, whose errors are more precise.
  void expect_room_for(long rows, const char* rows_what) const;

  [[noreturn]] void fail(const std::string& message) const;

  double finite_number(std::string_view field, const char* what) const;
  /// A finite number in [min, max]; the error names both bounds.
  double number_in_range(std::string_view field, const char* what, double min, double max) const;
  long integer(std::string_view field, const char* what) const;

private:
  std::string_view text_;
  std::string source_;
  std::size_t position_ = 0;
  std::size_t line_number_ = 0;
  bool at_end_ = false;
  std::string_view line_;
  std::vector<std::string_view> fields_;
};

/// Formats with the C locale, independent of the process locale. Throws std::invalid_argument,
/// naming the value, on a non-finite number or one too large for a fixed-point field.
std::string format_fixed(double value, int decimals);

/// A short spelling for messages: 1e+06 becomes 1e6, 0.0003 stays 0.0003.
std::string short_number(double value);

}  // namespace sorter::exchange
