#pragma once
/// \file
/// Pinhole camera with radtan (OpenCV/ROS "plumb_bob") or equidistant (OpenCV fisheye / Kalibr
/// "equidistant") distortion, on the raw sensor grid.

#include <opencv2/core.hpp>

#include <array>
#include <string>

#include "the_sean/geometry/se3.hpp"
#include "the_sean/util/config.hpp"

namespace the_sean {

enum class DistortionModel { kNone, kRadTan, kEquidistant };
const EnumNames<DistortionModel>& DistortionModelNames();  // none|radtan|equidistant

struct CameraIntrinsics {
  int width = 0;   ///< raw sensor width [px]
  int height = 0;  ///< raw sensor height [px]
  double fx = 0, fy = 0, cx = 0, cy = 0;  ///< [px]
  DistortionModel model = DistortionModel::kNone;
  /// radtan: k1 k2 p1 p2 k3; equidistant: k1 k2 k3 k4 (the 5th entry unused).
  std::array<double, 5> dist{};

  cv::Matx33d K() const;
  /// Distortion coefficients as OpenCV wants them (4 for equidistant, 5 for radtan, empty for none).
  cv::Mat D() const;

  /// Normalised image point (x/z, y/z) -> distorted normalised point.
  Vec2 DistortNormalized(const Vec2& xn) const;
  /// Camera-frame point -> raw pixel (with distortion). False if z <= 0.
  bool Project(const Vec3& p_cam, Vec2* px) const;
  /// Raw pixel -> undistorted normalised point (iterative inversion, converged to 1e-12).
  /// Newton (radtan: 2-D with step halving; equidistant: on theta) to machine precision, so that
  /// Project((xn, 1)) of the result xn reproduces px to ~1e-12 px. NaN (both entries) where the
  /// distortion cannot be inverted (outside its monotonic range / beyond 90 deg for equidistant).
  Vec2 UndistortToNormalized(const Vec2& px) const;
};

}  // namespace the_sean
