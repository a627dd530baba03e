#include "the_sean/representation/time_surface.hpp"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cmath>

#include "representation/identity_maps.hpp"
#include "the_sean/util/rng.hpp"

namespace the_sean {
namespace {

using testing::IdentityMaps;

uint8_t Reference(int64_t dt_ns, double tau_ms) {
  return cv::saturate_cast<uint8_t>(255.0 * std::exp(-static_cast<double>(dt_ns) / (tau_ms * 1e6)));
}

/// Event time that makes the 8-bit TS exactly `level` at time t (middle of the level's interval).
int64_t TimeForLevel(int level, int64_t t_ns, double tau_ms) {
  return t_ns - static_cast<int64_t>(std::llround(-tau_ms * 1e6 * std::log(level / 255.0)));
}

TEST(TimeSurfaceLut, MatchesRoundedExponential) {
  for (double tau : {30.0, 20.0, 0.5}) {
    TimeSurfaceLut lut(tau);
    Rng rng(7);
    const int64_t span = static_cast<int64_t>(tau * 1e6 * 7.0);
    for (int i = 0; i < 200000; ++i) {
      const int64_t dt = static_cast<int64_t>(rng.UniformInt(static_cast<uint64_t>(span)));
      ASSERT_EQ(lut(dt), Reference(dt, tau)) << "tau " << tau << " dt " << dt;
    }
    // Around every level boundary (where rounding flips), to the nanosecond.
    for (int k = 1; k <= 255; ++k) {
      const double b = tau * 1e6 * std::log(255.0 / (k - 0.5));
      for (int64_t d = -3; d <= 3; ++d) {
        const int64_t dt = static_cast<int64_t>(std::floor(b)) + d;
        if (dt >= 0) {
          ASSERT_EQ(lut(dt), Reference(dt, tau)) << "tau " << tau << " dt " << dt;
        }
      }
    }
    EXPECT_EQ(lut(0), 255);
    EXPECT_EQ(lut(-1), 0);  // events after the render time are absent
    EXPECT_EQ(lut(span * 10), 0);
  }
}

TEST(ActiveEventSurface, KeepsLatestTimePerPixel) {
  ActiveEventSurface sae(4, 3);
  EventArray ev;
  ev.push_back(1, 2, 100, 1);
  ev.push_back(3, 0, 150, 0);
  ev.push_back(1, 2, 200, 0);  // same pixel, later, other polarity: polarity ignored
  sae.Update(ev);
  EXPECT_EQ(sae.at(1, 2), 200);
  EXPECT_EQ(sae.at(3, 0), 150);
  EXPECT_EQ(sae.at(0, 0), ActiveEventSurface::kNever);
  sae.Clear();
  EXPECT_EQ(sae.at(1, 2), ActiveEventSurface::kNever);
}

/// A vertical band (rows 5..14) of a left-to-right sweep: column x fires so that TS(x) = 60 + 3x.
struct Sweep {
  static constexpr int kW = 48, kH = 20;
  RectificationMaps maps = IdentityMaps(kW, kH);
  ActiveEventSurface sae{kW, kH};
  int64_t t = 1'000'000'000;
  explicit Sweep(double tau_ms) {
    EventArray ev;
    for (int x = 0; x < kW; ++x) {
      for (int y = 5; y < 15; ++y) ev.push_back(x, y, TimeForLevel(60 + 3 * x, t, tau_ms), 1);
    }
    sae.Update(ev);
  }
};

TEST(TimeSurfaceBuilder, EsvoTsOfAnalyticSweep) {
  Sweep s(30.0);
  TimeSurfaceOptions o;  // ESVO: tau 30 ms, 3x3 median, Gaussian 5 for tracking
  TimeSurfaceBuilder b(o, s.maps, s.maps);
  cv::Mat raw;
  b.RenderRaw(s.sae, s.t, &raw);
  for (int x = 0; x < Sweep::kW; ++x) {
    EXPECT_EQ(raw.at<uint8_t>(10, x), 60 + 3 * x);
    EXPECT_EQ(raw.at<uint8_t>(2, x), 0);
  }
  TimeSurfaceFrame f;
  b.Build(s.sae, s.sae, s.t, &f);
  EXPECT_EQ(f.t_ns, s.t);
  // Interior of the band: columns are constant and monotonic, so the 3x3 median keeps them; the
  // identity remap at integer positions is exact.
  for (int x = 1; x < Sweep::kW - 1; ++x) {
    EXPECT_EQ(f.ts_left.at<uint8_t>(10, x), 60 + 3 * x) << x;
    EXPECT_EQ(f.ts_right.at<uint8_t>(10, x), 60 + 3 * x) << x;
  }
  // Negative TS of a linear ramp: the Gaussian keeps the ramp, so d/du = -3 and d/dv = 0 inside.
  for (int x = 4; x < Sweep::kW - 4; ++x) {
    EXPECT_FLOAT_EQ(f.tracking.neg_ts.at<float>(10, x), 255.0f - (60 + 3 * x)) << x;
    EXPECT_FLOAT_EQ(f.tracking.grad_x.at<float>(10, x), -3.0f) << x;
    EXPECT_FLOAT_EQ(f.tracking.grad_y.at<float>(10, x), 0.0f) << x;
  }
  // Outside the band nothing fired: negative TS 255 far from it.
  EXPECT_FLOAT_EQ(f.tracking.neg_ts.at<float>(0, 20), 255.0f);
}

TEST(TimeSurfaceBuilder, OrderOfOperationsPerSystem) {
  // A non-identity rectification (shift by 0.5 px and scale) so that median and remap do not commute.
  const int W = 40, H = 30;
  RectificationMaps m = IdentityMaps(W, H);
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x) {
      m.rect_to_raw_x.at<float>(y, x) = 0.9f * x + 1.3f;
      m.rect_to_raw_y.at<float>(y, x) = 0.95f * y + 0.7f;
    }
  }
  ActiveEventSurface sae(W, H);
  EventArray ev;
  Rng rng(3);
  const int64_t t = 500'000'000;
  for (int i = 0; i < 600; ++i) {
    ev.push_back(static_cast<uint16_t>(rng.UniformInt(W)), static_cast<uint16_t>(rng.UniformInt(H)),
                 t - static_cast<int64_t>(rng.UniformInt(60'000'000)), 1);
  }
  // Sort by time (the surface stores the latest per pixel).
  std::vector<std::size_t> order(ev.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return ev.t_ns[a] < ev.t_ns[b]; });
  EventArray sorted;
  for (std::size_t i : order) sorted.push_back(ev.x[i], ev.y[i], ev.t_ns[i], 1);
  sae.Update(sorted);

  for (TimeSurfaceMode mode : {TimeSurfaceMode::kEsvo, TimeSurfaceMode::kEsvo2}) {
    TimeSurfaceOptions o;
    o.mode = mode;
    o.decay_ms = mode == TimeSurfaceMode::kEsvo ? 30.0 : 20.0;
    TimeSurfaceBuilder b(o, m, m);
    cv::Mat raw;
    b.RenderRaw(sae, t, &raw);
    cv::Mat expect, tmp, unfiltered;
    if (mode == TimeSurfaceMode::kEsvo) {
      cv::medianBlur(raw, tmp, 3);
      cv::remap(tmp, expect, m.rect_to_raw_x, m.rect_to_raw_y, cv::INTER_LINEAR, cv::BORDER_CONSTANT, 0);
    } else {
      cv::remap(raw, unfiltered, m.rect_to_raw_x, m.rect_to_raw_y, cv::INTER_LINEAR, cv::BORDER_CONSTANT, 0);
      cv::medianBlur(unfiltered, expect, 3);
    }
    TimeSurfaceFrame f;
    b.BuildLeft(sae, t, &f);
    EXPECT_EQ(cv::norm(f.ts_left, expect, cv::NORM_INF), 0.0) << static_cast<int>(mode);

    cv::Mat base;
    if (mode == TimeSurfaceMode::kEsvo) {
      cv::GaussianBlur(expect, base, cv::Size(5, 5), 0.0);
    } else {
      // OS-TS: zero pixels of the unfiltered rectified TS filled with its 7x7 box blur.
      cv::Mat blurred;
      cv::blur(unfiltered, blurred, cv::Size(7, 7));
      base = unfiltered.clone();
      for (int y = 0; y < H; ++y) {
        for (int x = 0; x < W; ++x) {
          if (unfiltered.at<uint8_t>(y, x) == 0) base.at<uint8_t>(y, x) = blurred.at<uint8_t>(y, x);
        }
      }
    }
    for (int y = 0; y < H; ++y) {
      for (int x = 0; x < W; ++x) {
        ASSERT_FLOAT_EQ(f.tracking.neg_ts.at<float>(y, x), 255.0f - base.at<uint8_t>(y, x));
      }
    }
    // Gradients are Sobel / 8 of the negative TS.
    cv::Mat gx;
    cv::Sobel(f.tracking.neg_ts, gx, CV_32F, 1, 0, 3);
    EXPECT_LT(cv::norm(gx / 8.0, f.tracking.grad_x, cv::NORM_INF), 1e-5);
  }
}

TEST(TimeSurfaceBuilder, EventsAfterRenderTimeAreAbsent) {
  Sweep s(20.0);
  TimeSurfaceOptions o;
  o.decay_ms = 20.0;
  TimeSurfaceBuilder b(o, s.maps, s.maps);
  cv::Mat raw;
  // Render 1 ms before the sweep's reference time: the newest columns fired after it.
  const int64_t t = s.t - 1'000'000;
  b.RenderRaw(s.sae, t, &raw);
  for (int x = 0; x < Sweep::kW; ++x) {
    const int64_t dt = t - s.sae.at(x, 10);
    EXPECT_EQ(raw.at<uint8_t>(10, x), dt < 0 ? 0 : Reference(dt, 20.0)) << x;
  }
}

}  // namespace
}  // namespace the_sean
