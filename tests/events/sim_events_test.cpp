// Event generation against analytic truth: fronto-parallel textured plane under pure translation.

#include <gtest/gtest.h>

#include <cmath>

#include "events/sim_test_util.hpp"
#include "the_sean/util/error.hpp"

namespace the_sean {
namespace {

using testing::AnalyticTexture;
using testing::ConstantVelocity;
using testing::FrontoParallelPlane;
using testing::PinholeCamera;
using testing::PinholeSpec;

constexpr int64_t kT0 = 100 * kNsPerSec;

struct Collected {
  std::vector<EventArray> cams;
  int chunks = 0;
  bool chunks_ordered = true;
};

EventSimulator::Sink Collect(Collected* c, std::size_t ncam) {
  c->cams.assign(ncam, EventArray());
  return [c](const std::vector<EventArray>& chunk) {
    ++c->chunks;
    for (std::size_t i = 0; i < chunk.size(); ++i) {
      if (!chunk[i].empty() && !c->cams[i].empty() && chunk[i].t_ns.front() < c->cams[i].t_ns.back()) {
        c->chunks_ordered = false;
      }
      c->cams[i].Append(chunk[i], 0, chunk[i].size());
    }
  };
}

SensorOptions Clean(double contrast) {
  SensorOptions s;
  s.clean = true;
  s.contrast_pos = s.contrast_neg = contrast;
  return s;
}

TEST(EventSimulator, EventCountPerPixelMatchesLogIntensityChangeOverThreshold) {
  // L(u) = -2.5 + 2 sin(2 pi u / P) on a plane at Z = 1 m; the camera translates 1 m along x, so
  // pixel (x, y) sees L(X0(x) + s) for s in [0, 1]: expected events = integral |dL| / C.
  const PinholeSpec cam;
  const double Z = 1.0, C = 0.05, A = 2.0;
  const int log2n = 10;
  const SimCamera left = PinholeCamera(cam);
  const double texel_m = 0.35 * Z * left.rays.alpha_min;  // texel 0.35 px at the plane
  const double period = (1 << log2n) * texel_m / 2.0;    // two periods per texture
  auto L = [&](double u) { return -2.5 + A * std::sin(2.0 * M_PI * u / period); };
  const std::vector<Texture> tex = {AnalyticTexture(log2n, texel_m, 1.0 / 0.35, [&](double u, double) { return L(u); })};
  const double half = 20.0;
  Scene scene = FrontoParallelPlane(Z, half, texel_m);
  const double speed = 2.0, duration = 0.5;
  EventSimulator sim(scene, &tex, ConstantVelocity(kT0, duration, Vec3(speed, 0, 0)), {left}, Clean(C), RenderOptions(),
                     0.35, Z, 1, 1);
  Collected out;
  sim.Run(kT0, kT0 + static_cast<int64_t>(duration * 1e9), Collect(&out, 1));
  std::vector<int> count(static_cast<std::size_t>(cam.width * cam.height), 0);
  for (std::size_t k = 0; k < out.cams[0].size(); ++k) ++count[out.cams[0].y[k] * cam.width + out.cams[0].x[k]];
  double expected_total = 0.0, actual_total = 0.0;
  for (int y = 0; y < cam.height; ++y) {
    for (int x = 0; x < cam.width; ++x) {
      const double u0 = Z * left.rays.x[static_cast<std::size_t>(y) * cam.width + x] + half;  // plane coordinate at t0
      double tv = 0.0;
      const int steps = 4000;
      for (int i = 0; i < steps; ++i) {
        tv += std::abs(L(u0 + speed * duration * (i + 1) / steps) - L(u0 + speed * duration * i / steps));
      }
      expected_total += tv / C;
      const int n = count[static_cast<std::size_t>(y) * cam.width + x];
      actual_total += n;
      // Per pixel (the criterion): within 5% of the log-intensity change over C.
      ASSERT_NEAR(n, tv / C, 0.05 * tv / C) << "pixel " << x << "," << y;
    }
  }
  ASSERT_GT(expected_total, 1e4);
  EXPECT_NEAR(actual_total / expected_total, 1.0, 0.05) << actual_total << " events, expected " << expected_total;
  // The ideal sensor loses less than one threshold per pixel per reversal: never more events than
  // the bound, and within 3% of it here.
  EXPECT_LE(actual_total, expected_total * 1.005);
  EXPECT_GT(actual_total, expected_total * 0.97);
}

// Left and right pinhole cameras (right one b to the right), a plane with vertical edges.
struct StereoSetup {
  PinholeSpec spec;
  double Z = 1.7, b = 0.1;
  std::vector<Texture> tex;
  Scene scene;
  std::vector<SimCamera> cams;
  double texel_m = 0;
  StereoSetup() {
    spec.width = 96;
    spec.height = 32;
    cams.push_back(PinholeCamera(spec));
    SE3 T_left_right = SE3::Identity();
    T_left_right.translation() = Vec3(b, 0, 0);
    cams.push_back(PinholeCamera(spec, T_left_right));
    texel_m = 0.35 * Z * cams[0].rays.alpha_min;
    const int log2n = 9;
    const double n = 1 << log2n;
    const double sigma = 1.0 / 0.35;
    // Two vertical bars per period: edges at u = n/8, 3n/8 (texels) with Gaussian blur.
    tex.push_back(AnalyticTexture(log2n, texel_m, sigma, [&](double u, double) {
      const double t = u / texel_m;
      const double e = [&] {
        double a = 0.0;
        for (double c0 : {n / 8, n / 8 + n}) a += 0.5 * (std::erf((t - c0) / (std::sqrt(2) * sigma)) - std::erf((t - c0 - n / 4) / (std::sqrt(2) * sigma)));
        return a;
      }();
      return std::log(0.1 + 0.7 * std::min(1.0, e));
    }));
    scene = FrontoParallelPlane(Z, 10.0, texel_m);
  }
};

TEST(EventSimulator, FlowBoundOfATranslationIsTheAnalyticImageSpeedOnEveryTileGrid) {
  // Camera translating at v along x in front of a plane at Z: every point moves at v / Z in
  // normalised coordinates, so each tile's bound is 1.05 (the bound's margin) x its largest pixel
  // magnification x v / Z, and the largest over tiles is 1.05 mag_max v / Z. With the scene's
  // nearest depth at Z / 2, unseen geometry beyond the right border (whose flow points into the
  // image) may be twice as near: the right border tiles' bound doubles. Widths 40, 64, 88, 128, 152
  // with 16 px tiles give rows of 3, 4, 6, 8 and 10 tiles: for groups of 4 tiles (SSE2) and of 8
  // (AVX2, where the CPU has it) the scalar path, one group with both borders in its lanes, and
  // overlapping groups.
  const double Z = 2.0, v = 1.5;
  std::vector<int> lanes = {4};
  if (__builtin_cpu_supports("avx2")) lanes.push_back(8);
  for (int width : {40, 64, 88, 128, 152}) {
    for (int lane : lanes) {
      for (double near_factor : {1.0, 0.5}) {
        RenderOptions render;
        render.lanes = lane;
        PinholeSpec cam;
        cam.width = width;
        cam.height = 48;  // three rows of tiles
        const SimCamera left = PinholeCamera(cam);
        const double texel_m = 0.35 * Z * left.rays.alpha_min;
        const std::vector<Texture> tex = {
            AnalyticTexture(8, texel_m, 1.0 / 0.35, [](double u, double) { return -2.0 + std::sin(40.0 * u); })};
        EventSimulator sim(FrontoParallelPlane(Z, 20.0, texel_m), &tex, ConstantVelocity(kT0, 0.2, Vec3(v, 0, 0)),
                           {left}, Clean(0.1), render, 0.35, near_factor * Z, 1, 1);
        Collected out;
        sim.Run(kT0, kT0 + 50 * kNsPerMs, Collect(&out, 1));
        float mag_max = 0.0f;
        for (float m : left.rays.mag) mag_max = std::max(mag_max, m);
        const double expected = 1.05 * mag_max * v / (near_factor * Z);
        EXPECT_NEAR(sim.stats().max_flow_bound_px_s / expected, 1.0, 1e-5)
            << "width " << width << " lanes " << lane << " near " << near_factor;
        // Per tile: the content moves towards -x, so the near unseen geometry can enter the right
        // column (from the right) and the top and bottom rows (from the diagonal neighbours above /
        // below, whose flow is within the 5 degree tolerance of pointing inwards), not the others.
        const std::vector<float> f = sim.TileFlowBounds(0);
        const int nx = (width + 15) / 16, ny = 3;
        ASSERT_EQ(f.size(), static_cast<std::size_t>(nx * ny));
        for (int ty = 0; ty < ny; ++ty) {
          for (int tx = 0; tx < nx; ++tx) {
            float mag = 0.0f;  // the tile's largest magnification
            for (int y = 16 * ty; y < std::min(cam.height, 16 * ty + 16); ++y) {
              for (int x = 16 * tx; x < std::min(width, 16 * tx + 16); ++x) {
                mag = std::max(mag, left.rays.mag[static_cast<std::size_t>(y) * width + x]);
              }
            }
            const bool enters = near_factor < 1.0 && (ty == 0 || ty == ny - 1 || tx == nx - 1);
            const double e = 1.05 * mag * v / ((enters ? near_factor : 1.0) * Z);
            EXPECT_NEAR(f[static_cast<std::size_t>(ty * nx + tx)] / e, 1.0, 1e-5)
                << "tile " << tx << "," << ty << " width " << width << " lanes " << lane << " near " << near_factor;
          }
        }
        EXPECT_GT(out.cams[0].size(), 100u) << "width " << width;
      }
    }
  }
}

TEST(EventSimulator, RightCameraSeesEdgesAtLeftMinusFocalTimesBaselineOverDepth) {
  StereoSetup s;
  // Ideal thresholds, but references starting at random levels so that the threshold phase of
  // the pixels does not correlate between the cameras.
  SensorOptions o = Clean(0.1);
  o.clean = false;
  o.contrast_sigma = o.refractory_us = o.leak_hz = o.shot_noise_hz = 0.0;
  o.hot_pixels = 0;
  o.random_initial_reference = true;
  EventSimulator sim(s.scene, &s.tex, ConstantVelocity(kT0, 0.4, Vec3(0.5, 0, 0)), s.cams, o, RenderOptions(), 0.35, s.Z,
                     3, 1);
  Collected out;
  sim.Run(kT0, kT0 + 400 * kNsPerMs, Collect(&out, 2));
  ASSERT_GT(out.cams[0].size(), 1000u);
  const double disparity = s.spec.f * s.b / s.Z;  // 3.53 px
  // The right image is the left one shifted by the disparity at every instant, so in any time
  // window the mean event column differs by it (windows with events near the border are skipped).
  double sum = 0.0, weight = 0.0;
  int windows = 0;
  for (int64_t w0 = kT0 + 10 * kNsPerMs; w0 + 10 * kNsPerMs <= kT0 + 400 * kNsPerMs; w0 += 10 * kNsPerMs) {
    double mean[2] = {0, 0};
    int n[2] = {0, 0};
    bool border = false;
    for (int c = 0; c < 2; ++c) {
      const EventArray& e = out.cams[static_cast<std::size_t>(c)];
      for (std::size_t k = e.LowerBound(w0); k < e.LowerBound(w0 + 10 * kNsPerMs); ++k) {
        border = border || e.x[k] < 6 || e.x[k] >= s.spec.width - 6;
        mean[c] += e.x[k];
        ++n[c];
      }
    }
    if (border || n[0] < 100 || n[1] < 100) continue;
    ++windows;
    const double d = mean[0] / n[0] - mean[1] / n[1];
    EXPECT_NEAR(d, disparity, 0.6) << "window at " << (w0 - kT0) / kNsPerMs << " ms";
    sum += d * std::min(n[0], n[1]);
    weight += std::min(n[0], n[1]);
  }
  ASSERT_GE(windows, 10);
  EXPECT_NEAR(sum / weight, disparity, 0.1);
}

SensorOptions Noisy() {
  SensorOptions s;  // defaults: mismatch, refractory, leak, shot noise, hot pixels all on
  s.shot_noise_hz = 20.0;
  return s;
}

TEST(EventSimulator, OutputIsSortedAndIdenticalForOneAndTwoThreads) {
  StereoSetup s;
  Collected a, b;
  for (int threads : {1, 2}) {
    EventSimulator sim(s.scene, &s.tex, ConstantVelocity(kT0, 0.3, Vec3(0.4, 0.1, 0.05)), s.cams, Noisy(),
                       RenderOptions(), 0.35, 1.0, 99, threads);
    sim.Run(kT0, kT0 + 300 * kNsPerMs, Collect(threads == 1 ? &a : &b, 2));
  }
  for (int c = 0; c < 2; ++c) {
    const EventArray& e = a.cams[static_cast<std::size_t>(c)];
    ASSERT_GT(e.size(), 1000u);
    EXPECT_TRUE(a.chunks_ordered);
    for (std::size_t k = 1; k < e.size(); ++k) {
      const bool ordered = e.t_ns[k - 1] < e.t_ns[k] ||
                           (e.t_ns[k - 1] == e.t_ns[k] && e.y[k - 1] * 96 + e.x[k - 1] <= e.y[k] * 96 + e.x[k]);
      ASSERT_TRUE(ordered) << "camera " << c << " event " << k;
    }
    EXPECT_GT(e.t_ns.front(), kT0);
    EXPECT_LE(e.t_ns.back(), kT0 + 300 * kNsPerMs);
    const EventArray& f = b.cams[static_cast<std::size_t>(c)];
    EXPECT_EQ(e.t_ns, f.t_ns);
    EXPECT_EQ(e.x, f.x);
    EXPECT_EQ(e.y, f.y);
    EXPECT_EQ(e.p, f.p);
  }
}

TEST(EventSimulator, PerTileScheduleKeepsTheEventCountOfTheGlobalSchedule) {
  StereoSetup s;
  std::size_t counts[2];
  int64_t renders[2];
  for (int per_tile : {0, 1}) {
    RenderOptions r;
    r.per_tile_schedule = per_tile != 0;
    r.tile_px = 8;
    // Rotation plus translation: the flow differs over the image.
    Trajectory k;
    for (int i = 0; i <= 40; ++i) {
      k.Push(kT0 + i * 10 * kNsPerMs,
             MakeSE3(Eigen::Quaterniond(Eigen::AngleAxisd(2.0 * i * 0.01, Vec3::UnitZ())), Vec3(1.5 * i * 0.01, 0, 0)));
    }
    EventSimulator sim(s.scene, &s.tex, Se3Spline(k), {s.cams[0]}, Clean(0.1), r, 0.35, s.Z, 1, 1);
    Collected out;
    sim.Run(kT0, kT0 + 390 * kNsPerMs, Collect(&out, 1));
    counts[per_tile] = out.cams[0].size();
    renders[per_tile] = sim.stats().cameras[0].pixel_renders;
  }
  ASSERT_GT(counts[0], 1000u);
  EXPECT_NEAR(static_cast<double>(counts[1]) / counts[0], 1.0, 0.02);
  EXPECT_LT(renders[1], renders[0]);
}

TEST(EventSimulator, RefractoryDropsEventsButTheReferenceAdvances) {
  StereoSetup s;
  SensorOptions clean = Clean(0.05), refr = Clean(0.05);
  refr.clean = false;
  refr.contrast_sigma = 0;
  refr.leak_hz = 0;
  refr.shot_noise_hz = 0;
  refr.hot_pixels = 0;
  refr.random_initial_reference = false;
  refr.refractory_us = 5000;  // 5 ms
  std::size_t n_clean, n_refr;
  int64_t dropped;
  std::vector<EventArray> ev(2);
  for (int k = 0; k < 2; ++k) {
    EventSimulator sim(s.scene, &s.tex, ConstantVelocity(kT0, 0.2, Vec3(0.5, 0, 0)), {s.cams[0]}, k == 0 ? clean : refr,
                       RenderOptions(), 0.35, s.Z, 1, 1);
    Collected out;
    sim.Run(kT0, kT0 + 200 * kNsPerMs, Collect(&out, 1));
    ev[static_cast<std::size_t>(k)] = out.cams[0];
    (k == 0 ? n_clean : n_refr) = out.cams[0].size();
    if (k == 1) dropped = sim.stats().cameras[0].refractory_dropped;
  }
  EXPECT_LT(n_refr, n_clean);
  EXPECT_EQ(static_cast<int64_t>(n_refr) + dropped, static_cast<int64_t>(n_clean));  // same crossings
  // No two events of one pixel closer than the refractory period.
  std::vector<int64_t> last(static_cast<std::size_t>(96 * 32), -1);
  for (std::size_t k = 0; k < ev[1].size(); ++k) {
    int64_t& l = last[static_cast<std::size_t>(ev[1].y[k] * 96 + ev[1].x[k])];
    if (l >= 0) {
      EXPECT_GE(ev[1].t_ns[k] - l, 5 * kNsPerMs);
    }
    l = ev[1].t_ns[k];
  }
}

TEST(EventSimulator, NoiseRatesOfAStaticCamera) {
  StereoSetup s;
  SensorOptions o;
  o.shot_noise_hz = 5.0;
  o.leak_hz = 1.0;
  o.hot_pixels = 3;
  o.hot_pixel_hz_min = o.hot_pixel_hz_max = 100.0;
  EventSimulator sim(s.scene, &s.tex, ConstantVelocity(kT0, 2.0, Vec3::Zero()), {s.cams[0]}, o, RenderOptions(), 0.35,
                     s.Z, 5, 2);
  Collected out;
  sim.Run(kT0, kT0 + 2 * kNsPerSec, Collect(&out, 1));
  const double pixels = 96 * 32, duration = 2.0;
  const CameraSimStats& st = sim.stats().cameras[0];
  // Static scene: every signal event is a leak event (ON): a pixel whose reference starts at
  // ref = L - C + 2 C u fires at (2u + k) / rate, i.e. rate * T - 0.5 events on average.
  EXPECT_NEAR(st.signal_events / pixels, o.leak_hz * duration - 0.5, 0.1 * (o.leak_hz * duration - 0.5));
  // Shot and hot-pixel noise.
  EXPECT_NEAR(st.noise_events / duration, o.shot_noise_hz * pixels + 3 * 100.0, 0.1 * (o.shot_noise_hz * pixels + 300.0));
  int on = 0;
  for (uint8_t p : out.cams[0].p) on += p;
  EXPECT_GT(on, static_cast<int>(out.cams[0].size() / 2));  // leak events are all ON
}

TEST(EventSimulator, RejectsBadInput) {
  StereoSetup s;
  RenderOptions r;
  r.max_motion_px = 0.8;
  EXPECT_THROW(EventSimulator(s.scene, &s.tex, ConstantVelocity(kT0, 0.2, Vec3::Zero()), s.cams, Clean(0.1), r, 0.35,
                              1.0, 1, 1),
               ConfigError);
  EventSimulator sim(s.scene, &s.tex, ConstantVelocity(kT0, 0.2, Vec3::Zero()), s.cams, Clean(0.1), RenderOptions(), 0.35,
                     1.0, 1, 1);
  EXPECT_THROW(sim.Run(kT0, kT0 + kNsPerSec, [](const std::vector<EventArray>&) {}), DataError);
}

}  // namespace
}  // namespace the_sean
