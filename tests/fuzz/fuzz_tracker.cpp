// SPDX-License-Identifier: GPL-3.0-or-later
// The tracker fed whole frame sequences built from arbitrary bytes: detections in and around the
// base case's camera window, coincident and crowded ones, gaps in time, and now and then a value
// the protocol refuses (NaN, a coordinate beyond its range, a time that goes back). A frame is
// processed or refused (RefusedFrame), nothing else; every prediction and command is finite and
// names an existing valve.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>

#include "sorter/exchange/frame_file.h"
#include "sorter/tracking/tracker.h"

namespace tracking = sorter::tracking;
namespace exchange = sorter::exchange;

namespace {

// The bytes, read front to back; zeros once they are used up.
class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  bool empty() const { return at_ >= size_; }
  std::uint8_t byte() { return at_ < size_ ? data_[at_++] : 0; }
  double unit() { return (static_cast<double>(byte()) * 256.0 + byte()) / 65535.0; }  // [0, 1]
  double raw() {
    double value = 0.0;
    std::uint8_t bytes[sizeof value];
    for (std::uint8_t& b : bytes) b = byte();
    std::memcpy(&value, bytes, sizeof value);
    return value;
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_, at_ = 0;
};

tracking::TrackerParameters base_scene() {
  tracking::TrackerParameters p;
  p.bar = tracking::NozzleBar{-0.09, 0.09, 16};
  p.flight.jets = tracking::JetPlane{0.075, -0.0264629, 0.608063, 0.793889};
  p.flight.belt_end_x = 0.0;
  p.flight.release_z = 0.00103525;
  p.management.window_x_max = 0.0;
  p.management.belt_speed = 1.1;
  return p;
}

void require_finite(double value) {
  if (!std::isfinite(value)) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes bytes(data, size);
  tracking::TrackerParameters parameters = base_scene();
  if (bytes.byte() % 2) parameters.motion.kind = tracking::MotionModelKind::constant_velocity;
  tracking::Tracker tracker{parameters};
  double time = 0.0;
  for (long index = 0; !bytes.empty() && index < 32; ++index) {
    exchange::Frame frame;
    frame.index = index;
    const std::uint8_t step = bytes.byte();
    time += step == 255 ? -0.01 : 0.005 * (1 + step % 4);  // missed frames; once in a while backwards
    frame.time = time;
    const int count = bytes.byte() % 32;
    for (int k = 0; k < count; ++k) {
      exchange::Detection d;
      const std::uint8_t kind = bytes.byte();
      if (kind == 255) {
        d.x = bytes.raw();  // anything, NaN and 1e300 included
        d.y = bytes.raw();
      } else if (kind >= 240 && !frame.detections.empty()) {
        d = frame.detections.back();  // a coincident copy
      } else {
        d.x = -0.11 + 0.12 * bytes.unit();
        d.y = -0.1 + 0.2 * bytes.unit();
      }
      d.color = kind % 2;
      frame.detections.push_back(d);
    }
    try {
      const tracking::FrameResult& result = tracker.process(frame);
      for (const tracking::Prediction& p : result.predictions) {
        for (const double v : {p.t_exit, p.x_exit, p.y_exit, p.vx, p.vy, p.t_bar, p.y_bar}) require_finite(v);
        if (p.nozzle < 0 || p.nozzle >= 16) std::abort();
      }
      for (const exchange::ValveCommand& c : result.commands) {
        require_finite(c.t_open);
        require_finite(c.t_close);
        if (c.valve < 0 || c.valve >= 16 || c.t_close < c.t_open) std::abort();
      }
    } catch (const tracking::RefusedFrame&) {
      time = std::fabs(time) + 1.0;  // the next frame starts later than anything refused
    }
  }
  return 0;
}
