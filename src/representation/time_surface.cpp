#include "the_sean/representation/time_surface.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "the_sean/util/error.hpp"

namespace the_sean {

// ---------------------------------------------------------------------------------------------
// ActiveEventSurface
// ---------------------------------------------------------------------------------------------

ActiveEventSurface::ActiveEventSurface(int width, int height)
    : width_(width), height_(height), last_ns_(static_cast<std::size_t>(width) * height, kNever) {
  TSB_ENSURE(width > 0 && height > 0, DataError, "ActiveEventSurface: invalid size {}x{}", width, height);
}

void ActiveEventSurface::Update(const EventArray& events, std::size_t begin, std::size_t end) {
  TSB_ASSERT(end <= events.size() && begin <= end);
  const uint16_t* x = events.x.data();
  const uint16_t* y = events.y.data();
  const int64_t* t = events.t_ns.data();
  int64_t* last = last_ns_.data();
  for (std::size_t i = begin; i < end; ++i) {
    // Sources validate pixel ranges; a bad index here is a programming error, so it is checked
    // (one compare per event) rather than silently written out of bounds.
    TSB_ASSERT(x[i] < width_ && y[i] < height_);
    last[static_cast<std::size_t>(y[i]) * width_ + x[i]] = t[i];
  }
}

void ActiveEventSurface::Clear() { std::fill(last_ns_.begin(), last_ns_.end(), kNever); }

// ---------------------------------------------------------------------------------------------
// TimeSurfaceLut
// ---------------------------------------------------------------------------------------------

TimeSurfaceLut::TimeSurfaceLut(double decay_ms) {
  TSB_ENSURE(decay_ms > 0.0 && decay_ms <= kMaxTimeSurfaceDecayMs, ConfigError,
             "time surface: decay_ms must be in (0, {}] (got {})", kMaxTimeSurfaceDecayMs, decay_ms);
  const double tau_ns = decay_ms * 1e6;
  // The value 255 exp(-dt/tau) rounds to >= k while dt < tau ln(255 / (k - 0.5)).
  thr_ns_.assign(256, 0);
  for (int k = 1; k <= 255; ++k) {
    thr_ns_[k] = static_cast<int64_t>(std::ceil(tau_ns * std::log(255.0 / (k - 0.5))));
  }
  // Consecutive thresholds are >= tau ln(255.5/254.5) ~ tau/255 apart; bins of tau/1024 (<= 1 us)
  // therefore hold at most one threshold.
  bin_ns_ = std::clamp<int64_t>(static_cast<int64_t>(tau_ns / 1024.0), 1, 1000);
  const int64_t n_bins = thr_ns_[1] / bin_ns_ + 1;
  level_.resize(static_cast<std::size_t>(n_bins));
  int level = 255;
  for (int64_t b = 0; b < n_bins; ++b) {
    const int64_t dt = b * bin_ns_;
    while (level > 0 && dt >= thr_ns_[level]) --level;
    level_[static_cast<std::size_t>(b)] = static_cast<uint8_t>(level);
  }
}

// ---------------------------------------------------------------------------------------------
// TimeSurfaceBuilder
// ---------------------------------------------------------------------------------------------

namespace {

void CheckMaps(const RectificationMaps& m, const char* which) {
  TSB_ENSURE(m.raw_width > 0 && m.raw_height > 0 && m.rect_width > 0 && m.rect_height > 0, DataError,
             "time surface: {} rectification maps are empty", which);
  TSB_ENSURE(m.rect_to_raw_x.type() == CV_32FC1 && m.rect_to_raw_y.type() == CV_32FC1 &&
                 m.rect_to_raw_x.rows == m.rect_height && m.rect_to_raw_x.cols == m.rect_width &&
                 m.rect_to_raw_y.size() == m.rect_to_raw_x.size(),
             DataError, "time surface: {} rect_to_raw maps must be CV_32FC1 {}x{}", which, m.rect_width,
             m.rect_height);
}

}  // namespace

TimeSurfaceBuilder::TimeSurfaceBuilder(const TimeSurfaceOptions& options, const RectificationMaps& left,
                                       const RectificationMaps& right)
    : options_(options), left_(left), right_(right), lut_(options.decay_ms) {
  options_.Check("time_surface");
  CheckMaps(left_, "left");
  CheckMaps(right_, "right");
  // Fixed-point maps give the same result as the float maps (cv::remap converts float maps to the
  // same INTER_TAB_SIZE fixed point internally) and skip that conversion at every render.
  cv::convertMaps(left_.rect_to_raw_x, left_.rect_to_raw_y, remap1_[0], remap2_[0], CV_16SC2, false);
  cv::convertMaps(right_.rect_to_raw_x, right_.rect_to_raw_y, remap1_[1], remap2_[1], CV_16SC2, false);
}

void TimeSurfaceBuilder::RenderRaw(const ActiveEventSurface& sae, int64_t t_ns, cv::Mat* ts_raw_u8) const {
  ts_raw_u8->create(sae.height(), sae.width(), CV_8U);
  const int64_t* last = sae.data().data();
  for (int y = 0; y < sae.height(); ++y) {
    uint8_t* row = ts_raw_u8->ptr<uint8_t>(y);
    const int64_t* l = last + static_cast<std::size_t>(y) * sae.width();
    for (int x = 0; x < sae.width(); ++x) {
      // kNever gives a huge positive dt -> 0; events after t give dt < 0 -> 0.
      row[x] = l[x] == ActiveEventSurface::kNever ? 0 : lut_(t_ns - l[x]);
    }
  }
}

void TimeSurfaceBuilder::RenderRect(const ActiveEventSurface& sae, int camera, int64_t t_ns, cv::Mat* out,
                                    cv::Mat* unfiltered) const {
  const RectificationMaps& maps = camera == 0 ? left_ : right_;
  TSB_ENSURE(sae.width() == maps.raw_width && sae.height() == maps.raw_height, DataError,
             "time surface: event surface {}x{} does not match the raw sensor {}x{}", sae.width(), sae.height(),
             maps.raw_width, maps.raw_height);
  cv::Mat raw;
  RenderRaw(sae, t_ns, &raw);
  const int k = options_.median_blur_kernel;
  if (options_.mode == TimeSurfaceMode::kEsvo) {
    // ESVO: exp -> 8 bit -> median -> rectify (esvo_time_surface, time_surface_mode 0).
    if (k > 1) cv::medianBlur(raw, raw, k);
    cv::remap(raw, *out, remap1_[camera], remap2_[camera], cv::INTER_LINEAR, cv::BORDER_CONSTANT, 0);
    if (unfiltered != nullptr) out->copyTo(*unfiltered);
  } else {
    // ESVO2: exp -> 8 bit -> rectify -> median (ImageRepresentation, mode Fast).
    cv::remap(raw, *out, remap1_[camera], remap2_[camera], cv::INTER_LINEAR, cv::BORDER_CONSTANT, 0);
    if (unfiltered != nullptr) out->copyTo(*unfiltered);
    if (k > 1) cv::medianBlur(*out, *out, k);
  }
}

void TimeSurfaceBuilder::MakeTrackingMaps(const cv::Mat& ts_rect, const cv::Mat& ts_rect_unfiltered,
                                          TrackingMaps* out) const {
  cv::Mat base;  // CV_8U image whose negative is registered against
  if (options_.mode == TimeSurfaceMode::kEsvo) {
    // ESVO TimeSurfaceObservation::getTimeSurfaceNegative: 255 - GaussianBlur(TS, k x k, sigma auto)
    // on the 8-bit (median-filtered, rectified) TS.
    const int k = options_.tracking_blur_kernel;
    if (k > 1) {
      cv::GaussianBlur(ts_rect, base, cv::Size(k, k), 0.0);
    } else {
      base = ts_rect;
    }
  } else {
    // ESVO2 OS-TS: the unfiltered rectified TS with its zero pixels replaced by a box blur of it.
    cv::Mat blurred;
    const int b = options_.os_ts_blur_size;
    cv::blur(ts_rect_unfiltered, blurred, cv::Size(b, b));
    base = ts_rect_unfiltered.clone();
    blurred.copyTo(base, ts_rect_unfiltered == 0);
  }
  base.convertTo(out->neg_ts, CV_32F, -1.0, 255.0);
  // Sobel 3x3 divided by 8: the derivative of the negative TS per pixel (ESVO tracking Jacobian).
  cv::Sobel(out->neg_ts, out->grad_x, CV_32F, 1, 0, 3, 1.0 / 8.0);
  cv::Sobel(out->neg_ts, out->grad_y, CV_32F, 0, 1, 3, 1.0 / 8.0);
}

void TimeSurfaceBuilder::Build(const ActiveEventSurface& left, const ActiveEventSurface& right, int64_t t_ns,
                               TimeSurfaceFrame* frame) const {
  BuildLeft(left, t_ns, frame);
  RenderRect(right, 1, t_ns, &frame->ts_right, nullptr);
}

void TimeSurfaceBuilder::BuildLeft(const ActiveEventSurface& left, int64_t t_ns, TimeSurfaceFrame* frame) const {
  frame->t_ns = t_ns;
  cv::Mat unfiltered;
  RenderRect(left, 0, t_ns, &frame->ts_left, options_.mode == TimeSurfaceMode::kEsvo2 ? &unfiltered : nullptr);
  MakeTrackingMaps(frame->ts_left, unfiltered, &frame->tracking);
}

}  // namespace the_sean
