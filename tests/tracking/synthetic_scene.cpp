#include "synthetic_scene.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include "the_sean/util/rng.hpp"

namespace the_sean::testing {

StereoRig MakeRectifiedRig(int width, int height, double f, double cx, double cy, double baseline_m) {
  StereoRig rig;
  for (CameraIntrinsics* c : {&rig.left, &rig.right}) {
    c->width = width;
    c->height = height;
    c->fx = c->fy = f;
    c->cx = cx;
    c->cy = cy;
    c->model = DistortionModel::kNone;
  }
  rig.P_left << f, 0, cx, 0, 0, f, cy, 0, 0, 0, 1, 0;
  rig.P_right = rig.P_left;
  rig.P_right(0, 3) = -f * baseline_m;
  rig.T_right_left.translation() = Vec3(-baseline_m, 0, 0);
  rig.rect_width = width;
  rig.rect_height = height;
  rig.source = "synthetic";
  return rig;
}

StereoRig MvsecLikeRig() { return MakeRectifiedRig(346, 260, 199.653, 177.433, 126.812, 0.09988); }
StereoRig DsecLikeRig() { return MakeRectifiedRig(640, 480, 534.094, 335.446, 223.233, 0.5990); }

std::vector<Vec3> MakeEdgeScene(const StereoRig& rig, uint64_t seed, const EdgeSceneOptions& o) {
  Rng rng(seed);
  const double f = rig.fx(), cx = rig.cx(), cy = rig.cy();
  const double w = rig.rect_width, h = rig.rect_height, m = o.margin_px;
  auto back_project = [&](double u, double v, double z) { return Vec3((u - cx) / f * z, (v - cy) / f * z, z); };
  auto depth = [&]() { return 1.0 / rng.Uniform(1.0 / o.max_depth_m, 1.0 / o.min_depth_m); };
  std::vector<Vec3> pts;
  const double scale = w / 346.0;  // edge lengths in proportion to the image
  for (int s = 0; s < o.num_segments; ++s) {
    const double len = scale * rng.Uniform(20.0, 90.0);
    const double ang = rng.Uniform(0.0, M_PI);
    const double du = 0.5 * len * std::cos(ang), dv = 0.5 * len * std::sin(ang);
    const double uc = rng.Uniform(m + std::abs(du), w - 1 - m - std::abs(du));
    const double vc = rng.Uniform(m + std::abs(dv), h - 1 - m - std::abs(dv));
    const double z = depth();
    const double slant = rng.Uniform(0.8, 1.25);  // depth ratio of the two ends
    const Vec3 a = back_project(uc - du, vc - dv, z), b = back_project(uc + du, vc + dv, z * slant);
    const int n = static_cast<int>(std::ceil(len / o.spacing_px * std::max(1.0, slant)));
    for (int i = 0; i <= n; ++i) pts.push_back(a + (b - a) * (static_cast<double>(i) / n));
  }
  for (int c = 0; c < o.num_circles; ++c) {
    const double rad = scale * rng.Uniform(6.0, 25.0);
    const double uc = rng.Uniform(m + rad, w - 1 - m - rad), vc = rng.Uniform(m + rad, h - 1 - m - rad);
    const double z = depth();
    const int n = static_cast<int>(std::ceil(2.0 * M_PI * rad / o.spacing_px));
    for (int i = 0; i < n; ++i) {
      const double phi = 2.0 * M_PI * i / n;
      pts.push_back(back_project(uc + rad * std::cos(phi), vc + rad * std::sin(phi), z));
    }
  }
  return pts;
}

TrackingMaps RenderNegativeTs(const StereoRig& rig, const std::vector<Vec3>& points_ref, const SE3& T_cur_ref,
                              const RenderOptions& o) {
  const int W = rig.rect_width, H = rig.rect_height;
  cv::Mat d2(H, W, CV_64F, cv::Scalar(std::numeric_limits<double>::infinity()));
  const int R = static_cast<int>(std::ceil(4.0 * o.sigma_px));
  for (const Vec3& p : points_ref) {
    const Vec3 pc = T_cur_ref * p;
    if (pc.z() <= 1e-6) continue;
    const Eigen::Vector4d ph(pc.x(), pc.y(), pc.z(), 1.0);
    const Vec3 x = rig.P_left * ph;
    const double u = x.x() / x.z(), v = x.y() / x.z();
    const int u0 = static_cast<int>(std::floor(u)), v0 = static_cast<int>(std::floor(v));
    for (int y = std::max(0, v0 - R); y <= std::min(H - 1, v0 + R + 1); ++y) {
      double* row = d2.ptr<double>(y);
      for (int xx = std::max(0, u0 - R); xx <= std::min(W - 1, u0 + R + 1); ++xx) {
        const double dd = (xx - u) * (xx - u) + (y - v) * (y - v);
        if (dd < row[xx]) row[xx] = dd;
      }
    }
  }
  TrackingMaps maps;
  maps.neg_ts.create(H, W, CV_32F);
  const double inv = 1.0 / (2.0 * o.sigma_px * o.sigma_px);
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x) {
      const double dd = d2.at<double>(y, x);
      maps.neg_ts.at<float>(y, x) = std::isfinite(dd) ? static_cast<float>(255.0 * (1.0 - std::exp(-dd * inv))) : 255.0f;
    }
  }
  if (o.blur_kernel > 1) cv::GaussianBlur(maps.neg_ts, maps.neg_ts, cv::Size(o.blur_kernel, o.blur_kernel), 0.0);
  cv::Sobel(maps.neg_ts, maps.grad_x, CV_32F, 1, 0, 3, 1.0 / 8.0);
  cv::Sobel(maps.neg_ts, maps.grad_y, CV_32F, 0, 1, 3, 1.0 / 8.0);
  return maps;
}

SE3 MotionOffset(const Vec3& axis, double angle_rad, const Vec3& t) {
  return MakeSE3(ExpSO3(axis.normalized() * angle_rad), t);
}

double RotationErrorDeg(const SE3& A, const SE3& B) {
  return LogSO3((A.inverse() * B).linear()).norm() * 180.0 / M_PI;
}

double TranslationErrorM(const SE3& A, const SE3& B) { return (A.translation() - B.translation()).norm(); }

}  // namespace the_sean::testing
