#pragma once
/// \file
/// Events as structure-of-arrays. Coordinates are raw (distorted) sensor pixels; the optional
/// rectified coordinates (xr, yr) are filled by an event source from the calibration's
/// raw->rectified look-up table (NaN where the pixel has no rectified image).

#include <cstddef>
#include <cstdint>
#include <vector>

namespace the_sean {

/// Time-ordered events of one camera.
struct EventArray {
  std::vector<uint16_t> x;     ///< raw column [px]
  std::vector<uint16_t> y;     ///< raw row [px]
  std::vector<int64_t> t_ns;   ///< timestamp [ns], non-decreasing
  std::vector<uint8_t> p;      ///< polarity: 1 = ON (brightness increase), 0 = OFF
  std::vector<float> xr, yr;   ///< rectified coordinates [px] (empty if not rectified)

  std::size_t size() const { return t_ns.size(); }
  bool empty() const { return t_ns.empty(); }
  bool rectified() const { return !xr.empty(); }
  void clear() {
    x.clear();
    y.clear();
    t_ns.clear();
    p.clear();
    xr.clear();
    yr.clear();
  }
  void reserve(std::size_t n) {
    x.reserve(n);
    y.reserve(n);
    t_ns.reserve(n);
    p.reserve(n);
  }
  void push_back(uint16_t xx, uint16_t yy, int64_t t, uint8_t pol) {
    x.push_back(xx);
    y.push_back(yy);
    t_ns.push_back(t);
    p.push_back(pol);
  }
  /// Appends events [begin, end) of `o` (with rectified coordinates if both have them).
  void Append(const EventArray& o, std::size_t begin, std::size_t end);
  /// Removes the first n events.
  void EraseFront(std::size_t n);
  /// Index of the first event with t >= t_ns (binary search).
  std::size_t LowerBound(int64_t t) const;
};

/// Events of both cameras over the same time span.
struct StereoEvents {
  EventArray left;
  EventArray right;
  void clear() {
    left.clear();
    right.clear();
  }
};

}  // namespace the_sean
