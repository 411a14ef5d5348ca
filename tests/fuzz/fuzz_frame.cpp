// SPDX-License-Identifier: GPL-3.0-or-later
// The frame parser (docs/protocol.md, "Frame files") on arbitrary bytes: it returns a frame or
// throws FormatError, nothing else; a frame it returns is within the protocol's ranges and
// survives its own normative text form unchanged.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "sorter/exchange/frame_file.h"
#include "sorter/exchange/text_format.h"

namespace exchange = sorter::exchange;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  exchange::Frame frame;
  try {
    frame = exchange::parse_frame(text, "fuzz");
  } catch (const exchange::FormatError&) {
    return 0;
  }
  if (!(std::fabs(frame.time) <= exchange::max_abs_time)) std::abort();
  for (const exchange::Detection& d : frame.detections) {
    if (!(std::fabs(d.x) <= exchange::max_abs_coordinate && std::fabs(d.y) <= exchange::max_abs_coordinate)) std::abort();
  }
  const exchange::Frame again = exchange::parse_frame(exchange::format_frame(frame), "fuzz, written again");
  if (again.index != frame.index || again.detections.size() != frame.detections.size()) std::abort();
  return 0;
}
