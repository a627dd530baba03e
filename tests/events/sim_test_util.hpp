#pragma once
/// \file
/// Analytic fixtures for the simulator tests: pinhole cameras, a fronto-parallel plane, textures
/// given by closed-form log intensity, constant-velocity motion.

#include <cmath>
#include <functional>
#include <vector>

#include "the_sean/events/sim/event_simulator.hpp"
#include "the_sean/events/sim/renderer.hpp"
#include "the_sean/events/sim/scene.hpp"
#include "the_sean/events/sim/spline.hpp"
#include "the_sean/events/sim/texture.hpp"
#include "the_sean/util/time.hpp"

namespace the_sean::testing {

struct PinholeSpec {
  int width = 64, height = 48;
  double f = 60.0;
  double cx() const { return 0.5 * (width - 1); }
  double cy() const { return 0.5 * (height - 1); }
};

inline SimCamera PinholeCamera(const PinholeSpec& s, const SE3& T_left_cam = SE3::Identity()) {
  SimCamera c;
  c.rays = RayTable::Pinhole(s.width, s.height, s.f, s.f, s.cx(), s.cy());
  c.T_left_cam = T_left_cam;
  return c;
}

/// Texture whose level-0 log intensity at texel centre (i + 0.5, j + 0.5) is log_fn(u_m, v_m)
/// with (u, v) = texel centre * texel_m; periodic with N = 2^size_log2 texels.
inline Texture AnalyticTexture(int size_log2, double texel_m, double sigma_texels,
                               const std::function<double(double, double)>& log_fn) {
  const int n = 1 << size_log2;
  std::vector<float> lin(static_cast<std::size_t>(n) * n);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) lin[static_cast<std::size_t>(j) * n + i] = static_cast<float>(std::exp(log_fn((i + 0.5) * texel_m, (j + 0.5) * texel_m)));
  }
  return Texture::FromLinear(std::move(lin), size_log2, sigma_texels);
}

/// Fronto-parallel square plane z = depth (world = initial left camera frame), u along x, v along y,
/// centred on the optical axis, texel size texel_m, no random offsets.
inline Scene FrontoParallelPlane(double depth, double half_size, double texel_m) {
  Scene s;
  s.kind = "test_plane";
  ScenePlane p = MakeRect(Vec3(-half_size, -half_size, depth), Vec3::UnitX(), Vec3::UnitY(), 2 * half_size,
                          2 * half_size, 0, "plane");
  p.texel_m = texel_m;
  s.planes.push_back(p);
  s.near_m = depth;
  s.sky_log = 0.0;
  return s;
}

/// Knots of a constant-velocity translation (no rotation), 100 Hz, starting at t0 at the origin:
/// the natural cubic spline of linear data is exactly linear.
inline Se3Spline ConstantVelocity(int64_t t0_ns, double duration_s, const Vec3& v) {
  Trajectory k;
  const int n = static_cast<int>(std::ceil(duration_s * 100.0)) + 1;
  for (int i = 0; i <= n; ++i) {
    const double t = i * 0.01;
    k.Push(t0_ns + static_cast<int64_t>(i) * 10 * kNsPerMs, MakeSE3(Eigen::Quaterniond::Identity(), v * t));
  }
  return Se3Spline(k);
}

}  // namespace the_sean::testing
