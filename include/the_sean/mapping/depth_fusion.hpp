#pragma once
/// \file
/// Inverse-depth points, the per-step depth frame and ESVO's Student-t fusion
/// (esvo.md 3.5 / 3.6; ESVO core/DepthFusion.cpp, container/DepthPoint.cpp, DepthRegularization.cpp).
///
/// A depth frame is rebuilt from scratch at every mapping step: every point set of the fusion
/// window is propagated into the frame's camera (p' = T_frame_cam p, rho' = 1/z', scalar variance
/// Jacobian J = T(2,2) / (T(2,0) x/z + T(2,1) y/z + T(2,3)/z + T(2,2))^2), and lands on a 2x2
/// (fusion_radius 0) or 3x3 block of target pixels, where it is inserted, Student-t fused with a
/// compatible estimate, or resolved against an incompatible one (occlusion rule, then "smaller
/// variance and smaller residual wins").
///
/// Conventions (deviation from ESVO noted): pixel (col, row) has its centre at (col, row), the
/// OpenCV convention used by the rectification maps; ESVO places it at (col + 0.5, row + 0.5).

#include <cstdint>
#include <vector>

#include "the_sean/geometry/se3.hpp"
#include "the_sean/geometry/stereo_rig.hpp"

namespace the_sean {

class ThreadPool;

/// Rectified stereo pinhole model of the rig (P_left, P_right; left P(:,3) = 0).
struct RectifiedCamera {
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  Mat34 P_left = Mat34::Zero(), P_right = Mat34::Zero();
  double baseline = 0;  ///< [m]
  double fb = 0;        ///< 0.5 (fx + fy) baseline [px m] (disparity range, as ESVO)

  static RectifiedCamera FromRig(const StereoRig& rig);
  /// Point of the rectified left camera seen at pixel x with inverse depth rho.
  Vec3 Backproject(const Vec2& x, double rho) const {
    const double z = 1.0 / rho;
    return Vec3((x.x() - cx) / fx * z, (x.y() - cy) / fy * z, z);
  }
  /// Left projection; false if z <= 0.
  bool ProjectLeft(const Vec3& p, Vec2* x) const {
    if (p.z() <= 0.0) return false;
    *x = Vec2(fx * p.x() / p.z() + cx, fy * p.y() / p.z() + cy);
    return true;
  }
};

/// One inverse-depth estimate (ESVO DepthPoint).
struct DepthPoint {
  Vec2 x = Vec2::Zero();      ///< rectified left pixel [px]
  double inv_depth = -1.0;    ///< rho [1/m]; <= -1e-6 means invalid
  double variance = 0.0;      ///< sigma^2 of rho [1/m^2]
  double scale2 = 0.0;        ///< Student-t scale^2 of rho [1/m^2]
  double nu = 0.0;            ///< Student-t degrees of freedom
  double residual = 0.0;      ///< sum of squared (weighted) photometric residuals [TS^2]
  int age = 0;                ///< fusion count (Student-t fusion adds 2, as ESVO)
  Vec3 p_cam = Vec3::Zero();  ///< the point in the camera it is expressed in [m]
  int pose = 0;               ///< index of its camera pose in PointSet::T_world_cam

  bool valid() const { return inv_depth > -1e-6; }
  /// ESVO DepthPoint::valid(var, age, max, min).
  bool Valid(double var_threshold, int age_threshold, double rho_max, double rho_min) const {
    return valid() && age >= age_threshold && variance <= var_threshold && inv_depth <= rho_max &&
           inv_depth >= rho_min;
  }
};

/// The points produced by one mapping step (or by SGM), each expressed in its (virtual) camera.
struct PointSet {
  int64_t t_ns = 0;
  bool sgm = false;
  std::vector<SE3> T_world_cam;  ///< camera poses referenced by DepthPoint::pose
  std::vector<DepthPoint> points;
};

/// Student-t posterior of two inverse-depth estimates (ESVO DepthPoint::update_studentT on an
/// existing estimate a with observation b): nu = min(nu_a, nu_b);
/// mu = (s_b^2 mu_a + s_a^2 mu_b) / (s_a^2 + s_b^2);
/// s^2 = (nu + (mu_a - mu_b)^2 / (s_a^2 + s_b^2)) / (nu + 1) * s_a^2 s_b^2 / (s_a^2 + s_b^2);
/// then nu <- nu + 1, variance = nu / (nu - 2) s^2, age + 1.
void StudentTUpdate(double rho_b, double scale2_b, double nu_b, DepthPoint* a);
/// ESVO studentTCompatibleTest: |rho_a - rho_b| < 2 sigma_a or < 2 sigma_b.
bool StudentTCompatible(double rho_a, double var_a, double rho_b, double var_b);

/// Sparse depth frame on the rectified left grid: at most one point per pixel, iteration in
/// insertion order (deterministic).
class DepthMap {
 public:
  DepthMap() = default;
  DepthMap(int width, int height);
  void Reset(int width, int height);
  void Clear();
  int width() const { return width_; }
  int height() const { return height_; }
  /// Point at pixel (row, col) or nullptr.
  DepthPoint* at(int row, int col) {
    const int32_t i = index_[static_cast<std::size_t>(row) * width_ + col];
    return i < 0 ? nullptr : &points_[i];
  }
  const DepthPoint* at(int row, int col) const {
    const int32_t i = index_[static_cast<std::size_t>(row) * width_ + col];
    return i < 0 ? nullptr : &points_[i];
  }
  /// Inserts (the pixel must be empty) and returns the new point.
  DepthPoint& Insert(int row, int col, const DepthPoint& p);
  /// Removes every point for which keep(point) is false (order of the rest preserved).
  template <typename Pred>
  void KeepIf(Pred keep);
  std::size_t size() const { return points_.size(); }
  const std::vector<DepthPoint>& points() const { return points_; }
  std::vector<DepthPoint>& mutable_points() { return points_; }
  /// Pixel index (row * width + col) of the i-th point.
  int32_t pixel(std::size_t i) const { return pixels_[i]; }

 private:
  int width_ = 0, height_ = 0;
  std::vector<int32_t> index_;   ///< per pixel: point index or -1
  std::vector<DepthPoint> points_;
  std::vector<int32_t> pixels_;  ///< per point: its pixel
};

template <typename Pred>
void DepthMap::KeepIf(Pred keep) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < points_.size(); ++i) {
    if (keep(points_[i])) {
      if (n != i) {
        points_[n] = points_[i];
        pixels_[n] = pixels_[i];
      }
      index_[pixels_[n]] = static_cast<int32_t>(n);
      ++n;
    } else {
      index_[pixels_[i]] = -1;
    }
  }
  points_.resize(n);
  pixels_.resize(n);
}

/// Propagates `prior` (expressed in its camera) into the frame camera (T_frame_cam). Student-t
/// (scale^2 <- J^2 scale^2, nu kept, variance = nu/(nu-2) scale^2) or Gaussian (variance <- J^2
/// variance). False if the point falls behind the camera or outside [0, W) x [0, H).
bool PropagatePoint(const DepthPoint& prior, const SE3& T_frame_cam, const RectifiedCamera& cam, bool student_t,
                    DepthPoint* prop);

/// ESVO DepthFusion::update for one set: returns the number of compatible fusions.
int FuseSet(const PointSet& set, const SE3& T_world_frame, const RectifiedCamera& cam, int fusion_radius,
            DepthMap* map);
/// ESVO DepthFusion::naive_propagation (SGM initialisation): 2x2 targets; the nearer estimate
/// wins, then the smaller residual.
void NaivePropagation(const PointSet& set, const SE3& T_world_frame, const RectifiedCamera& cam, DepthMap* map);
/// ESVO SmartGrid::clean: keeps points with age >= age_threshold, variance <= var_threshold and
/// rho in [rho_min, rho_max].
void CleanMap(double var_threshold, int age_threshold, double rho_min, double rho_max, DepthMap* map);

struct RegularizationParams {
  int radius = 5;
  int min_neighbours = 8;
  int min_close = 8;
  bool update_map = true;  ///< see MappingOptions::regularization_updates_map
};
/// ESVO DepthRegularization::apply: for each valid point with more than min_neighbours valid
/// points in its (2R+1)^2 window (itself included), the window's points compatible with it (2
/// sigma test either way) are fused sequentially (Student-t, window raster order); with more than
/// min_close of them rho becomes the fused mean, otherwise the point is invalidated. Computed from
/// the unmodified map (parallel over points when `pool` is given).
void RegularizeMap(const RegularizationParams& params, const RectifiedCamera& cam, ThreadPool* pool,
                   DepthMap* map);

}  // namespace the_sean
