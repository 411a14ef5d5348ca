// SPDX-License-Identifier: GPL-3.0-or-later
// The jet-field reader (docs/jet-field-format.md) on arbitrary bytes: it returns a field or throws
// FormatError, nothing else, and never allocates for more cells than the text can hold.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "jet_field.h"
#include "sorter/exchange/text_format.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    sorter::jet::JetField::parse(text, "fuzz");
  } catch (const sorter::exchange::FormatError&) {
  }
  return 0;
}
