#pragma once
/// \file
/// Event representations rendered on demand at any time t (ESVO / ESVO2, esvo.md section 2):
///  - ActiveEventSurface: latest timestamp per raw pixel (polarity ignored), O(1) per event;
///  - the 8-bit rectified time surface TS(x) = 255 * exp(-(t - t_last(x)) / tau), 3x3 median,
///    with each system's order (ESVO: exp -> 8 bit -> median -> rectify; ESVO2: exp -> 8 bit ->
///    rectify -> median);
///  - the tracking maps: negative TS and its Sobel gradients / 8 (ESVO: 255 - GaussianBlur(TS);
///    ESVO2: 255 - OS-TS, where OS-TS fills TS == 0 with a box blur of the TS).

#include <opencv2/core.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "the_sean/events/event_types.hpp"
#include "the_sean/geometry/stereo_rig.hpp"
#include "the_sean/util/config.hpp"

namespace the_sean {

/// Latest event time per raw pixel; pixels that never fired hold kNever.
class ActiveEventSurface {
 public:
  static constexpr int64_t kNever = INT64_MIN / 4;
  ActiveEventSurface() = default;
  ActiveEventSurface(int width, int height);
  /// Inserts events (each t must be >= the previous one of the same pixel; the stream is sorted).
  void Update(const EventArray& events, std::size_t begin, std::size_t end);
  void Update(const EventArray& events) { Update(events, 0, events.size()); }
  int64_t at(int x, int y) const { return last_ns_[static_cast<std::size_t>(y) * width_ + x]; }
  int width() const { return width_; }
  int height() const { return height_; }
  const std::vector<int64_t>& data() const { return last_ns_; }
  void Clear();

 private:
  int width_ = 0, height_ = 0;
  std::vector<int64_t> last_ns_;
};

enum class TimeSurfaceMode { kEsvo, kEsvo2 };
const EnumNames<TimeSurfaceMode>& TimeSurfaceModeNames();  // esvo|esvo2

/// Largest time-surface decay [ms]: the decay lookup table has ~6 tau / min(tau / 1024, 1 us)
/// entries, 6 M at 1 s.
inline constexpr double kMaxTimeSurfaceDecayMs = 1000.0;

struct TimeSurfaceOptions {
  static constexpr bool kIsOptions = true;
  TimeSurfaceMode mode = TimeSurfaceMode::kEsvo;  ///< order of operations and tracking map (esvo|esvo2)
  double decay_ms = 30.0;          ///< tau of exp(-dt/tau) [ms] (ESVO 30, ESVO2 20)
  int median_blur_kernel = 3;      ///< median filter size [px] (odd; 1 = off)
  int tracking_blur_kernel = 5;    ///< ESVO: Gaussian kernel of the negative TS [px] (odd)
  int os_ts_blur_size = 7;         ///< ESVO2: box blur size of the OS-TS fill [px]

  template <class V>
  void Visit(V& v) {
    v.Enum("mode", mode, TimeSurfaceModeNames());
    v("decay_ms", decay_ms);
    v("median_blur_kernel", median_blur_kernel);
    v("tracking_blur_kernel", tracking_blur_kernel);
    v("os_ts_blur_size", os_ts_blur_size);
  }
  void Check(const std::string& path) const;
};

/// Negative TS (0 = fresh edge, 255 = nothing) and its gradients for registration.
struct TrackingMaps {
  cv::Mat neg_ts;  ///< CV_32F, rectified, values 0..255
  cv::Mat grad_x;  ///< CV_32F, d neg_ts / du (Sobel 3x3 / 8)
  cv::Mat grad_y;  ///< CV_32F, d neg_ts / dv
};

/// One stereo observation at time t.
struct TimeSurfaceFrame {
  int64_t t_ns = 0;
  cv::Mat ts_left;   ///< CV_8U rectified TS (median-filtered), for mapping
  cv::Mat ts_right;  ///< CV_8U rectified TS
  TrackingMaps tracking;  ///< from the left TS
};

/// 8-bit time-surface value round(255 exp(-dt / tau)) for an integer age dt [ns], exact (as
/// OpenCV's saturate_cast of the double product) and O(1): a table over dt in bins of <= 1 us holds
/// the level at each bin start, and the one threshold crossing a bin may contain is checked
/// against the exact crossing times thr_k = ceil(tau ln(255 / (k - 1/2))).
class TimeSurfaceLut {
 public:
  TimeSurfaceLut() = default;
  explicit TimeSurfaceLut(double decay_ms);  // decay_ms in (0, kMaxTimeSurfaceDecayMs]
  uint8_t operator()(int64_t dt_ns) const {
    if (dt_ns < 0) return 0;
    const uint64_t b = static_cast<uint64_t>(dt_ns) / static_cast<uint64_t>(bin_ns_);
    if (b >= level_.size()) return 0;
    int level = level_[b];
    if (level > 0 && dt_ns >= thr_ns_[level]) --level;
    return static_cast<uint8_t>(level);
  }

 private:
  int64_t bin_ns_ = 1000;
  std::vector<uint8_t> level_;   ///< level at the start of each bin
  std::vector<int64_t> thr_ns_;  ///< thr_ns_[k]: smallest dt with level < k (k = 1..255)
};

class TimeSurfaceBuilder {
 public:
  TimeSurfaceBuilder(const TimeSurfaceOptions& options, const RectificationMaps& left,
                     const RectificationMaps& right);
  /// Renders the left/right TS at t from the surfaces (events with t_last > t are treated as absent).
  void Build(const ActiveEventSurface& left, const ActiveEventSurface& right, int64_t t_ns,
             TimeSurfaceFrame* frame) const;
  /// Only the left rectified TS and the tracking maps (what tracking needs).
  void BuildLeft(const ActiveEventSurface& left, int64_t t_ns, TimeSurfaceFrame* frame) const;
  /// The raw-plane 8-bit TS before filtering/rectification (for tests).
  void RenderRaw(const ActiveEventSurface& sae, int64_t t_ns, cv::Mat* ts_raw_u8) const;
  const TimeSurfaceOptions& options() const { return options_; }

 private:
  /// Rectified TS of one camera; `unfiltered` (may be null) receives the rectified TS before the
  /// median filter (ESVO2's OS-TS input; for ESVO the median precedes rectification).
  void RenderRect(const ActiveEventSurface& sae, int camera, int64_t t_ns, cv::Mat* out, cv::Mat* unfiltered) const;
  void MakeTrackingMaps(const cv::Mat& ts_rect, const cv::Mat& ts_rect_unfiltered, TrackingMaps* out) const;
  TimeSurfaceOptions options_;
  const RectificationMaps& left_;
  const RectificationMaps& right_;
  TimeSurfaceLut lut_;
  cv::Mat remap1_[2], remap2_[2];  ///< fixed-point rect->raw maps (cv::convertMaps) per camera
};

}  // namespace the_sean
