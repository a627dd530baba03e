#pragma once
/// \file
/// A calibrated stereo event camera pair with its rectification.
///
/// Frames: "left"/"right" are the raw (distorted) cameras, "rect_left"/"rect_right" the rectified
/// ones. p_rect_left = R_rect_left * p_left. Rectified pixels follow P_left / P_right
/// (P_right(0,3) = -fx * baseline). All poses estimated by the pipeline are of rect_left.

#include <opencv2/core.hpp>

#include <string>
#include <vector>

#include "the_sean/geometry/camera.hpp"
#include "the_sean/geometry/se3.hpp"

namespace the_sean {

struct StereoRig {
  CameraIntrinsics left;   ///< raw left event camera
  CameraIntrinsics right;  ///< raw right event camera
  Mat3 R_rect_left = Mat3::Identity();   ///< left -> rect_left rotation
  Mat3 R_rect_right = Mat3::Identity();  ///< right -> rect_right rotation
  Mat34 P_left = Mat34::Zero();          ///< rectified left projection [px]
  Mat34 P_right = Mat34::Zero();         ///< rectified right projection [px]
  SE3 T_right_left = SE3::Identity();    ///< raw left -> raw right
  int rect_width = 0;                    ///< rectified image size [px]
  int rect_height = 0;
  std::string source;                    ///< which calibration file format it came from

  double fx() const { return P_left(0, 0); }
  double fy() const { return P_left(1, 1); }
  double cx() const { return P_left(0, 2); }
  double cy() const { return P_left(1, 2); }
  /// Baseline of the rectified pair [m]: norm of P_right(:,0:3)^-1 P_right(:,3) (as ESVO).
  double Baseline() const;
  /// f * b [px m]: disparity d [px] = fb / Z.
  double FocalBaseline() const { return 0.5 * (P_left(0, 0) + P_left(1, 1)) * Baseline(); }
  /// Pose of the rectified left camera in the raw left frame (T_left_rectleft = R_rect_left^T).
  SE3 T_left_rectleft() const;
  /// Throws DataError if sizes, focal lengths or the rectification are inconsistent.
  void Validate(const std::string& name) const;
};

/// Raw <-> rectified look-up tables for one camera of the rig.
struct RectificationMaps {
  int raw_width = 0, raw_height = 0;    ///< raw sensor size
  int rect_width = 0, rect_height = 0;  ///< rectified image size
  /// Raw pixel (x, y) -> rectified sub-pixel coordinates, row-major (index y * raw_width + x);
  /// NaN where the point falls outside the rectified image, i.e. outside
  /// [0, rect_width-1] x [0, rect_height-1] (the bilinear-interpolation domain).
  std::vector<float> raw_to_rect_x, raw_to_rect_y;
  /// Rectified pixel -> raw coordinates, CV_32FC1 maps for cv::remap.
  cv::Mat rect_to_raw_x, rect_to_raw_y;
  /// CV_8U rectified mask: 255 where the rectified pixel sees the raw sensor (remap of an all-ones
  /// image > 0.999, as ESVO builds it), else 0.
  cv::Mat valid_mask;

  /// Share of the raw sensor's pixels that land inside the rectified image (finite raw_to_rect);
  /// near 1 for a sound calibration, small when the distortion or rectification is wrong.
  double InsideFraction() const {
    std::size_t inside = 0;
    for (float x : raw_to_rect_x) inside += x == x ? 1 : 0;
    return raw_to_rect_x.empty() ? 0.0 : static_cast<double>(inside) / static_cast<double>(raw_to_rect_x.size());
  }

  bool RawToRect(int x, int y, float* xr, float* yr) const {
    const std::size_t i = static_cast<std::size_t>(y) * raw_width + x;
    *xr = raw_to_rect_x[i];
    *yr = raw_to_rect_y[i];
    return *xr == *xr;  // not NaN
  }
};

/// Rectified pixel coordinates of raw (distorted) pixels, not clipped to the rectified image:
/// cv::undistortPoints(Iter) / cv::fisheye::undistortPoints with R = R_rect and P(:,0:3), tight
/// termination criteria. Every result is verified by reprojecting R_rect^-1 P3^-1 (u, v, 1) into the
/// raw camera; entries that miss their raw pixel by more than 1e-6 px are NaN.
std::vector<Vec2> RawToRectPoints(const CameraIntrinsics& cam, const Mat3& R_rect, const Mat34& P,
                                  const std::vector<Vec2>& raw_px);
/// RawToRectPoints for every raw pixel: CV_64FC2, raw_height x raw_width, (x_rect, y_rect) at row y,
/// column x -- the layout of DSEC's rectify_map.h5 and MVSEC's *_{x,y}_map.txt (unclipped).
cv::Mat RawToRectGrid(const CameraIntrinsics& cam, const Mat3& R_rect, const Mat34& P);

/// Builds both maps with OpenCV (undistortPoints / fisheye::undistortPoints for raw->rect with
/// tight iteration criteria; initUndistortRectifyMap / fisheye variant for rect->raw).
RectificationMaps BuildRectificationMaps(const CameraIntrinsics& cam, const Mat3& R_rect, const Mat34& P,
                                         int rect_width, int rect_height);
/// Left and right maps of a rig.
RectificationMaps BuildLeftMaps(const StereoRig& rig);
RectificationMaps BuildRightMaps(const StereoRig& rig);

}  // namespace the_sean
