#pragma once
/// \file
/// Internal building blocks of the event sources: one validated raw event stream per camera
/// (format-specific: DSEC, MVSEC, RPG text) and the generic stereo source that merges two of them
/// by time, applies the raw->rectified look-up table and implements ReadUntil / SeekTo.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "the_sean/events/event_source.hpp"
#include "the_sean/events/event_types.hpp"

namespace the_sean::internal {

/// One camera's events in file order, validated (pixel inside the sensor, allowed polarity,
/// non-decreasing time), converted to x, y [px], t [ns], p in {0, 1}.
class CameraStream {
 public:
  virtual ~CameraStream() = default;
  /// Appends up to `max_events` next events to `out` (x, y, t_ns, p; no rectified coordinates).
  /// Returns false when the stream is exhausted (nothing appended).
  virtual bool Next(std::size_t max_events, EventArray* out) = 0;
  /// Moves forward to the first event with t >= t_ns (never backwards).
  virtual void SeekTo(int64_t t_ns) = 0;
  /// Count and first/last stamp (from metadata, or a lazy scan for text).
  virtual const StreamInfo& info() const = 0;
};

/// Raw pixel -> rectified coordinates, row-major (y * width + x), NaN where not rectifiable.
struct RectLut {
  int width = 0, height = 0;
  std::vector<float> x, y;
};

/// Stereo source over two camera streams. `block_events` bounds each refill (memory).
class StereoStreamSource : public StereoEventSource {
 public:
  StereoStreamSource(std::unique_ptr<CameraStream> left, std::unique_ptr<CameraStream> right,
                     std::shared_ptr<const RectLut> left_lut, std::shared_ptr<const RectLut> right_lut,
                     std::size_t block_events);
  bool ReadUntil(int64_t t_end_ns, StereoEvents* out) override;
  void SeekTo(int64_t t_ns) override;
  /// Stamp of the next event not yet returned (either camera), INT64_MAX when both are exhausted.
  int64_t NextTimeNs();
  const StreamInfo& left_info() const override { return left_.stream->info(); }
  const StreamInfo& right_info() const override { return right_.stream->info(); }

 private:
  struct Cam {
    std::unique_ptr<CameraStream> stream;
    std::shared_ptr<const RectLut> lut;
    EventArray buf;
    std::size_t pos = 0;
    bool done = false;
  };
  bool Refill(Cam* c);
  bool ReadCam(Cam* c, int64_t t_end_ns, EventArray* out);
  void SeekCam(Cam* c, int64_t t_ns);

  Cam left_, right_;
  std::size_t block_events_;
};

/// Fills e->xr/yr from `lut` for all events (x, y already validated against the sensor).
void ApplyRectLut(const RectLut& lut, EventArray* e);

/// Seconds (float64, as MVSEC stores them) -> ns: the exact nearest ns of the double value
/// (integer and fractional parts converted separately, so 1.5e9 s stamps lose nothing more).
/// False if not finite or out of the int64 ns range. Inline (once per MVSEC event): the fraction
/// v = frac 1e9 in [0, 1e9] is rounded half away from zero as std::llround does, i + [v - i >= 1/2]
/// with i = trunc(v), where v - i is exact (i <= v < i + 1 < 2^52).
inline bool DoubleSecondsToNs(double t_s, int64_t* t_ns) {
  if (!(std::fabs(t_s) <= 9.2e9)) return false;  // also NaN and +-inf
  const double s = std::floor(t_s);
  const double v = (t_s - s) * 1e9;  // t_s - s exact (Sterbenz), in [0, 1)
  const int64_t i = static_cast<int64_t>(v);
  *t_ns = static_cast<int64_t>(s) * 1000000000LL + i + (v - static_cast<double>(i) >= 0.5 ? 1 : 0);
  return true;
}
/// ns -> the double nearest to t_ns / 1e9 (integer and fractional parts combined once).
double NsToDoubleSeconds(int64_t t_ns);

/// floor(a / b) for b > 0.
inline int64_t FloorDiv(int64_t a, int64_t b) {
  const int64_t q = a / b;
  return (a % b != 0 && a < 0) ? q - 1 : q;
}

}  // namespace the_sean::internal
