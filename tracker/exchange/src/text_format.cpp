// SPDX-License-Identifier: GPL-3.0-or-later
#include "sorter/exchange/text_format.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>

namespace sorter::exchange {

namespace {

std::string quoted(std::string_view text) {
  constexpr std::size_t shown = 60;
  std::string out = "'";
  out.append(text.substr(0, shown));
  if (text.size() > shown) out += "...";
  out += "'";
  return out;
}

// The spellings the frame and command files write (-0.0834427, 5.095000000, 12) have at
// most 15 digits and no exponent: their digits are an integer m < 10^15 < 2^53 and their value
// m / 10^k with k <= 15, both exact doubles, so one IEEE division rounds it correctly (Clinger's
// fast path) and gives the bits from_chars gives, at a fraction of its cost. Anything else, and
// every malformed field, goes to from_chars, which decides.
bool parse_plain_decimal(const char* first, const char* last, double& value) {
  constexpr std::ptrdiff_t max_exact_digits = 15;
  constexpr double powers_of_ten[] = {1e0, 1e1, 1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                      1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15};
  const bool negative = first != last && *first == '-';
  const char* p = negative ? first + 1 : first;
  std::uint64_t digits = 0;  // wraps beyond 19 digits, refused below before it is used
  const auto read_digits = [&] {
    const char* const start = p;
    for (unsigned d; p != last && (d = static_cast<unsigned>(*p) - '0') <= 9; ++p) digits = digits * 10 + d;
    return p - start;
  };
  std::ptrdiff_t count = read_digits();
  if (count == 0) return false;
  std::ptrdiff_t decimals = 0;
  if (p != last && *p == '.') {
    ++p;
    decimals = read_digits();
    if (decimals == 0) return false;
    count += decimals;
  }
  if (p != last || count > max_exact_digits) return false;
  const double magnitude = static_cast<double>(digits) / powers_of_ten[decimals];
  value = negative ? -magnitude : magnitude;
  return true;
}

// A field as a double: true when all of it is one number (a leading '+' allowed).
bool parse_double(std::string_view field, double& value) {
  const char* first = field.data();
  const char* const last = field.data() + field.size();
  if (parse_plain_decimal(first, last, value)) return true;
  if (first != last && *first == '+') ++first;  // from_chars rejects a leading '+'
  const auto [end, error] = std::from_chars(first, last, value);
  return error == std::errc() && end == last;
}

}  // namespace

FormatError::FormatError(std::string source, std::size_t line, const std::string& message)
    : std::runtime_error(source + ":" + std::to_string(line) + ": " + message),
      source_(std::move(source)),
      line_(line) {}

LineReader::LineReader(std::string_view text, std::string source)
    : text_(text), source_(std::move(source)) {}

bool LineReader::next() {
  if (position_ >= text_.size()) {
    // Past the last line, errors point at the line that is missing.
    if (!at_end_) ++line_number_;
    at_end_ = true;
    line_ = {};
    fields_.clear();
    return false;
  }
  const std::size_t end = text_.find('\n', position_);
  const std::size_t stop = end == std::string_view::npos ? text_.size() : end;
  line_ = text_.substr(position_, stop - position_);
  if (!line_.empty() && line_.back() == '\r') line_.remove_suffix(1);
  position_ = stop + 1;
  ++line_number_;

  fields_.clear();
  const auto blank = [](char c) { return c == ' ' || c == '\t'; };
  const char* p = line_.data();
  const char* const line_end = p + line_.size();
  for (;;) {
    while (p != line_end && blank(*p)) ++p;
    if (p == line_end) break;
    const char* const start = p;
    while (p != line_end && !blank(*p)) ++p;
    fields_.emplace_back(start, static_cast<std::size_t>(p - start));
  }
  return true;
}

void LineReader::expect_end(const std::string& context) {
  while (next()) {
    if (!fields_.empty()) fail("expected the end of the file " + context + ", found " + quoted(line_));
  }
}

std::string_view LineReader::expect_keyword_line(std::string_view keyword) {
  const std::string expected = "'" + std::string(keyword) + " <value>'";
  if (!next()) fail("expected " + expected + ", found the end of the file");
  if (fields_.size() != 2 || fields_[0] != keyword) fail("expected " + expected + ", found " + quoted(line_));
  return fields_[1];
}

void LineReader::expect_room_for(long rows, const char* rows_what) const {
  const std::size_t room = text_.size() - std::min(position_, text_.size());
  const auto wanted = static_cast<unsigned long long>(rows);  // 2 * LONG_MAX fits: no overflow
  if (rows <= 0 || 2 * wanted - 1 <= room) return;
  fail("expected a count the rest of the file can hold: " + quoted(line_) + " needs at least " +
       std::to_string(2 * wanted - 1) + " bytes of " + rows_what + " (a character and a newline each), the file holds only " +
       std::to_string(room) + " bytes after it");
}

void LineReader::fail(const std::string& message) const { throw FormatError(source_, line_number_, message); }

double LineReader::finite_number(std::string_view field, const char* what) const {
  double value = 0.0;
  if (!parse_double(field, value) || !std::isfinite(value)) {
    fail(std::string("expected ") + what + " (a finite number), found " + quoted(field));
  }
  return value;
}

double LineReader::number_in_range(std::string_view field, const char* what, double min, double max) const {
  const auto refuse = [&] {
    fail(std::string("expected ") + what + " (a finite number from " + short_number(min) + " to " +
         short_number(max) + "), found " + quoted(field));
  };
  double value = 0.0;
  if (!parse_double(field, value) || !(value >= min && value <= max)) refuse();  // NaN fails too
  return value;
}

long LineReader::integer(std::string_view field, const char* what) const {
  long value = 0;
  const auto [end, error] = std::from_chars(field.data(), field.data() + field.size(), value);
  if (error != std::errc() || end != field.data() + field.size()) {
    fail(std::string("expected ") + what + " (an integer), found " + quoted(field));
  }
  return value;
}

std::string format_fixed(double value, int decimals) {
  if (!std::isfinite(value)) {
    throw std::invalid_argument("format_fixed: refusing to write the non-finite number " + short_number(value));
  }
  char buffer[128];
  const auto [end, error] = std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::fixed, decimals);
  if (error != std::errc()) {
    throw std::invalid_argument("format_fixed: " + short_number(value) + " is too large to write with " +
                                std::to_string(decimals) + " decimals");
  }
  return std::string(buffer, end);
}

std::string short_number(double value) {
  char buffer[32];
  const auto [end, error] = std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::general, 6);
  if (error != std::errc()) return "?";
  std::string text(buffer, end);
  // to_chars writes exponents as e+06 and e-07; messages read better as e6 and e-7.
  const std::size_t e = text.find('e');
  if (e == std::string::npos) return text;
  std::size_t digits = e + 1;
  std::string sign;
  if (text[digits] == '+' || text[digits] == '-') {
    if (text[digits] == '-') sign = "-";
    ++digits;
  }
  while (digits + 1 < text.size() && text[digits] == '0') ++digits;
  return text.substr(0, e + 1) + sign + text.substr(digits);
}

}  // namespace sorter::exchange
