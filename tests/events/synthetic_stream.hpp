#pragma once
/// \file
/// Header-only generator of long synthetic stereo event streams in time slices (bounded memory),
/// for the I/O benchmark and the RSS measurement tool: a few vertical edges sweeping across the
/// sensor (events clustered like real data, so compression ratios are realistic) plus 20 % uniform
/// noise, sorted stamps on a 1 us grid.

#include <algorithm>
#include <cstdint>
#include <vector>

#include "the_sean/events/event_types.hpp"
#include "the_sean/util/rng.hpp"

namespace the_sean::testing {

class SyntheticStream {
 public:
  SyntheticStream(int width, int height, double rate_evs_per_camera, int64_t t0_ns, uint64_t seed)
      : w_(width), h_(height), rate_(rate_evs_per_camera), t_(t0_ns), rng_(seed) {}

  /// Next slice [t, t + slice_ns) of both cameras.
  StereoEvents Next(int64_t slice_ns) {
    StereoEvents ev;
    Fill(&ev.left, slice_ns, 0);
    Fill(&ev.right, slice_ns, 7);
    t_ += slice_ns;
    return ev;
  }
  int64_t t_ns() const { return t_; }

 private:
  void Fill(EventArray* e, int64_t slice_ns, int shift) {
    const std::size_t n = static_cast<std::size_t>(rate_ * static_cast<double>(slice_ns) * 1e-9);
    offsets_.resize(n);
    for (auto& o : offsets_) o = static_cast<int64_t>(rng_.UniformInt(static_cast<uint64_t>(slice_ns / 1000))) * 1000;
    std::sort(offsets_.begin(), offsets_.end());
    e->reserve(n);
    const double phase = static_cast<double>(t_) * 1e-9 * 150.0;  // edges move at 150 px/s
    for (std::size_t i = 0; i < n; ++i) {
      uint16_t x, y;
      uint8_t p;
      if (rng_.UniformInt(5) == 0) {
        x = static_cast<uint16_t>(rng_.UniformInt(static_cast<uint64_t>(w_)));
        y = static_cast<uint16_t>(rng_.UniformInt(static_cast<uint64_t>(h_)));
        p = static_cast<uint8_t>(rng_.UniformInt(2));
      } else {
        const int edge = static_cast<int>(rng_.UniformInt(4));
        const double xe = edge * w_ / 4.0 + phase + shift + rng_.Normal() * 1.5;
        int xi = static_cast<int>(xe) % w_;
        if (xi < 0) xi += w_;
        x = static_cast<uint16_t>(xi);
        y = static_cast<uint16_t>(rng_.UniformInt(static_cast<uint64_t>(h_)));
        p = static_cast<uint8_t>(edge & 1);
      }
      e->push_back(x, y, t_ + offsets_[i], p);
    }
  }

  int w_, h_;
  double rate_;
  int64_t t_;
  Rng rng_;
  std::vector<int64_t> offsets_;
};

}  // namespace the_sean::testing
