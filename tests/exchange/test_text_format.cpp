// SPDX-License-Identifier: GPL-3.0-or-later
#include <catch2/catch.hpp>

#include <algorithm>
#include <charconv>
#include <clocale>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>

#include "sorter/exchange/text_format.h"

using namespace sorter::exchange;

namespace {

// The reference: glibc's strtod (correctly rounded, C locale), on the whole field.
bool strtod_reads(const std::string& field, double& value) {
  if (field.empty() || std::isspace(static_cast<unsigned char>(field[0]))) return false;
  char* end = nullptr;
  value = std::strtod(field.c_str(), &end);
  return end == field.c_str() + field.size();
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

std::string random_decimal(std::mt19937_64& random) {
  std::uniform_int_distribution<int> digit(0, 9), int_digits(1, 20), decimals(0, 26), sign(0, 2);
  std::string text;
  const int s = sign(random);
  if (s == 1) text += '-';
  if (s == 2) text += '+';
  for (int i = int_digits(random); i > 0; --i) text += static_cast<char>('0' + digit(random));
  const int d = decimals(random);
  if (d > 0) {
    text += '.';
    for (int i = 0; i < d; ++i) text += static_cast<char>('0' + digit(random));
  }
  return text;
}

}  // namespace

TEST_CASE("plain decimals read to the correctly rounded double, bit for bit", "[text]") {
  std::setlocale(LC_NUMERIC, "C");
  const LineReader reader("", "T");
  std::mt19937_64 random(20261218);
  long within_fast_path = 0;  // fields of at most 15 digits, no '+': the exact division's domain
  for (int i = 0; i < 200000; ++i) {
    const std::string field = random_decimal(random);
    double expected = 0.0;
    REQUIRE(strtod_reads(field, expected));
    const double read = reader.finite_number(field, "x");
    if (!same_bits(read, expected)) FAIL(field << ": read " << read << ", strtod " << expected);
    const auto digits = std::count_if(field.begin(), field.end(), [](char c) { return c >= '0' && c <= '9'; });
    if (digits <= 15 && field[0] != '+') ++within_fast_path;
  }
  // Both paths must be exercised: the fast one on a good share of the fields, from_chars on the rest.
  CHECK(within_fast_path > 20000);
  CHECK(within_fast_path < 180000);
}

TEST_CASE("the spellings the exchange files write read exactly", "[text]") {
  const LineReader reader("", "T");
  for (const char* field : {"-0.0834427", "0.0000001", "5.095000000", "1e-5", "-0", "-0.0", "9007199254740993",
                            "123456789012345678901234567890", "0.1234567890123456789012345"}) {
    double expected = 0.0;
    REQUIRE(strtod_reads(field, expected));
    CHECK(same_bits(reader.finite_number(field, "x"), expected));
  }
  CHECK(std::signbit(reader.finite_number("-0.0", "x")));
}

TEST_CASE("fields that are not one number are refused as before", "[text][errors]") {
  const LineReader reader("", "T");
  for (const char* field : {"", "-", "+", ".", "-.", "1.2.3", "1-", "0x10", "1,5", "--1", "+-1e3", "1 2", "nan",
                            "inf", "1e999", "12a"}) {
    double value = 0.0;
    const std::string text(field);
    const char* first = text.data();
    if (!text.empty() && *first == '+') ++first;
    const auto [end, error] = std::from_chars(first, text.data() + text.size(), value);
    const bool reference_accepts = error == std::errc() && end == text.data() + text.size() && std::isfinite(value);
    if (reference_accepts) {
      CHECK(same_bits(reader.finite_number(text, "x"), value));
    } else {
      CHECK_THROWS_AS(reader.finite_number(text, "x"), FormatError);
    }
  }
}
