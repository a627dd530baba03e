#pragma once
// Rectification maps of an undistorted, unrotated camera: rectified == raw, exactly.

#include <opencv2/core.hpp>

#include "the_sean/geometry/stereo_rig.hpp"

namespace the_sean::testing {

inline RectificationMaps IdentityMaps(int width, int height) {
  RectificationMaps m;
  m.raw_width = m.rect_width = width;
  m.raw_height = m.rect_height = height;
  m.raw_to_rect_x.resize(static_cast<std::size_t>(width) * height);
  m.raw_to_rect_y.resize(m.raw_to_rect_x.size());
  m.rect_to_raw_x.create(height, width, CV_32F);
  m.rect_to_raw_y.create(height, width, CV_32F);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      m.raw_to_rect_x[static_cast<std::size_t>(y) * width + x] = static_cast<float>(x);
      m.raw_to_rect_y[static_cast<std::size_t>(y) * width + x] = static_cast<float>(y);
      m.rect_to_raw_x.at<float>(y, x) = static_cast<float>(x);
      m.rect_to_raw_y.at<float>(y, x) = static_cast<float>(y);
    }
  }
  m.valid_mask = cv::Mat(height, width, CV_8U, cv::Scalar(255));
  return m;
}

/// A rectified pinhole pair (no distortion, identity rectification), right camera at +b along x.
inline StereoRig IdealRig(int width, int height, double f, double baseline) {
  StereoRig rig;
  for (CameraIntrinsics* c : {&rig.left, &rig.right}) {
    c->width = width;
    c->height = height;
    c->fx = c->fy = f;
    c->cx = 0.5 * (width - 1);
    c->cy = 0.5 * (height - 1);
    c->model = DistortionModel::kNone;
  }
  rig.P_left << f, 0, rig.left.cx, 0, 0, f, rig.left.cy, 0, 0, 0, 1, 0;
  rig.P_right = rig.P_left;
  rig.P_right(0, 3) = -f * baseline;
  rig.T_right_left.translation() = Vec3(-baseline, 0, 0);
  rig.rect_width = width;
  rig.rect_height = height;
  rig.source = "test";
  return rig;
}

}  // namespace the_sean::testing
