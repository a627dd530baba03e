#include "the_sean/geometry/stereo_rig.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <limits>

#include "the_sean/util/error.hpp"

namespace the_sean {

namespace {

cv::Matx33d ToCv(const Mat3& m) {
  cv::Matx33d out;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out(r, c) = m(r, c);
  }
  return out;
}

bool AllFinite(const CameraIntrinsics& c) {
  bool ok = std::isfinite(c.fx) && std::isfinite(c.fy) && std::isfinite(c.cx) && std::isfinite(c.cy);
  for (double d : c.dist) ok = ok && std::isfinite(d);
  return ok;
}

// Largest raw or rectified image side [px]: event coordinates are 16-bit and OpenCV's remap needs
// sizes below 2^15; event sensors are at most 1280 x 720 today.
constexpr int kMaxSensorPx = 8192;

void ValidateCamera(const CameraIntrinsics& c, const std::string& name, const char* which) {
  TSB_ENSURE(c.width > 0 && c.height > 0 && c.width <= kMaxSensorPx && c.height <= kMaxSensorPx, DataError,
             "{}: {} camera has image size {}x{} (each side must be in 1..{})", name, which, c.width, c.height,
             kMaxSensorPx);
  TSB_ENSURE(AllFinite(c), DataError, "{}: {} camera has non-finite intrinsics or distortion", name, which);
  TSB_ENSURE(c.fx > 0 && c.fy > 0, DataError, "{}: {} camera has focal lengths fx={} fy={} (must be > 0)", name,
             which, c.fx, c.fy);
  TSB_ENSURE(c.cx > 0 && c.cx < c.width && c.cy > 0 && c.cy < c.height, DataError,
             "{}: {} camera principal point ({}, {}) lies outside the {}x{} image", name, which, c.cx, c.cy, c.width,
             c.height);
  if (c.model == DistortionModel::kEquidistant) {
    TSB_ENSURE(c.dist[4] == 0.0, DataError, "{}: {} camera is equidistant (4 coefficients) but dist[4] = {}", name,
               which, c.dist[4]);
  }
  if (c.model == DistortionModel::kNone) {
    for (double d : c.dist) {
      TSB_ENSURE(d == 0.0, DataError, "{}: {} camera has distortion model none but non-zero coefficients", name,
                 which);
    }
  }
}

// Rotation check shared by the rectification matrices. Calibration files print >= 6 significant
// digits, so a genuine rotation is orthonormal to ~1e-6; 1e-4 flags corrupt matrices.
constexpr double kRotationTol = 1e-4;

void ValidateRotation(const Mat3& R, const std::string& name, const char* what) {
  const double orth = (R * R.transpose() - Mat3::Identity()).cwiseAbs().maxCoeff();
  TSB_ENSURE(std::isfinite(orth) && orth <= kRotationTol && R.determinant() > 0, DataError,
             "{}: {} is not a rotation (max |R R^T - I| = {:.3g}, det = {:.6g})", name, what, orth, R.determinant());
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

double StereoRig::Baseline() const {
  const Mat3 A = P_right.leftCols<3>();
  return (A.inverse() * P_right.col(3)).norm();
}

SE3 StereoRig::T_left_rectleft() const {
  SE3 T = SE3::Identity();
  T.linear() = R_rect_left.transpose();
  return T;
}

void StereoRig::Validate(const std::string& name) const {
  ValidateCamera(left, name, "left");
  ValidateCamera(right, name, "right");
  TSB_ENSURE(rect_width > 0 && rect_height > 0 && rect_width <= kMaxSensorPx && rect_height <= kMaxSensorPx,
             DataError, "{}: rectified image size {}x{} (each side must be in 1..{})", name, rect_width, rect_height,
             kMaxSensorPx);
  ValidateRotation(R_rect_left, name, "left rectification matrix");
  ValidateRotation(R_rect_right, name, "right rectification matrix");
  ValidateRotation(T_right_left.linear(), name, "T_right_left rotation");
  TSB_ENSURE(P_left.allFinite() && P_right.allFinite() && T_right_left.matrix().allFinite(), DataError,
             "{}: non-finite projection matrix or T_right_left", name);

  // Rectified projections: P_left = [K|0], P_right = [K | (-fx b, 0, 0)] with one K (no skew).
  const double f = P_left(0, 0);
  TSB_ENSURE(f > 0 && P_left(1, 1) > 0, DataError, "{}: rectified focal lengths {} {} must be > 0", name, f,
             P_left(1, 1));
  const double tol_k = 1e-9 * f;
  TSB_ENSURE(std::abs(P_left(0, 1)) <= tol_k && std::abs(P_left(1, 0)) <= tol_k &&
                 std::abs(P_left(2, 0)) <= 1e-12 && std::abs(P_left(2, 1)) <= 1e-12 &&
                 std::abs(P_left(2, 2) - 1.0) <= 1e-12,
             DataError, "{}: rectified left projection is not [fx 0 cx; 0 fy cy; 0 0 1]", name);
  TSB_ENSURE(P_left.col(3).cwiseAbs().maxCoeff() <= tol_k, DataError,
             "{}: rectified left projection must have a zero 4th column, has ({}, {}, {})", name, P_left(0, 3),
             P_left(1, 3), P_left(2, 3));
  TSB_ENSURE((P_right.leftCols<3>() - P_left.leftCols<3>()).cwiseAbs().maxCoeff() <= 1e-6 * f, DataError,
             "{}: left and right rectified projections have different intrinsics", name);
  TSB_ENSURE(P_right(0, 3) < 0 && std::abs(P_right(1, 3)) <= tol_k && std::abs(P_right(2, 3)) <= 1e-12, DataError,
             "{}: right rectified projection must carry only P(0,3) = -fx*baseline < 0, has ({}, {}, {})", name,
             P_right(0, 3), P_right(1, 3), P_right(2, 3));

  // Rectification consistent with the extrinsics: both rectified frames parallel
  // (R_rect_right R_right_left R_rect_left^T = I) and the rectified translation along -x with the
  // length of P's baseline. Tolerances reflect 6-digit calibration files (measured residuals of
  // the real files: <= 7e-7 rad, <= 4e-6 relative baseline).
  const Mat3 R_par = R_rect_right * T_right_left.linear() * R_rect_left.transpose();
  const double par = (R_par - Mat3::Identity()).cwiseAbs().maxCoeff();
  TSB_ENSURE(par <= kRotationTol, DataError,
             "{}: rectified frames are not parallel: max |R_rect_right R_right_left R_rect_left^T - I| = {:.3g}",
             name, par);
  const Vec3 t_rect = R_rect_right * T_right_left.translation();
  const double b_t = t_rect.norm();
  TSB_ENSURE(b_t > 0 && t_rect.x() < 0 && t_rect.tail<2>().norm() <= 1e-3 * b_t, DataError,
             "{}: rectified translation R_rect_right t_right_left = ({:.6g}, {:.6g}, {:.6g}) is not along -x", name,
             t_rect.x(), t_rect.y(), t_rect.z());
  const double b_p = Baseline();
  TSB_ENSURE(std::abs(b_p - b_t) <= 1e-3 * b_t, DataError,
             "{}: baseline of P_right ({:.6f} m) differs from |t_right_left| ({:.6f} m)", name, b_p, b_t);
}

std::vector<Vec2> RawToRectPoints(const CameraIntrinsics& cam, const Mat3& R_rect, const Mat34& P,
                                  const std::vector<Vec2>& raw_px) {
  std::vector<cv::Point2d> src(raw_px.size());
  for (std::size_t i = 0; i < raw_px.size(); ++i) src[i] = cv::Point2d(raw_px[i].x(), raw_px[i].y());
  std::vector<Vec2> out(raw_px.size(), Vec2(kNaN, kNaN));
  if (src.empty()) return out;

  const cv::Matx33d K = cam.K();
  const cv::Mat D = cam.D();
  const cv::Matx33d R = ToCv(R_rect);
  const Mat3 P3_eigen = P.leftCols<3>();
  const cv::Matx33d P3 = ToCv(P3_eigen);
  std::vector<cv::Point2d> dst;
  if (cam.model == DistortionModel::kEquidistant) {
    // Newton on theta; epsilon is the theta update [rad].
    cv::fisheye::undistortPoints(src, dst, K, D, R, P3,
                                 cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-14));
  } else {
    // Fixed-point iteration; epsilon is the reprojection error in raw pixels.
    cv::undistortPoints(src, dst, K, D, R, P3,
                        cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 1000, 1e-12));
  }
  TSB_ASSERT(dst.size() == src.size());

  // OpenCV reports no failure (radtan) or a -1e6 sentinel (fisheye); every result is checked by
  // reprojecting the rectified ray into the raw camera: p_raw = R_rect^-1 P3^-1 (u, v, 1). (The
  // exact inverse, not R^T: printed rectification matrices are orthonormal only to ~1e-6, which
  // would already move a pixel by ~1e-4 px.)
  const Mat3 M_inv = (P3_eigen * R_rect).inverse();
  for (std::size_t i = 0; i < dst.size(); ++i) {
    const Vec3 ray = M_inv * Vec3(dst[i].x, dst[i].y, 1.0);
    Vec2 back;
    if (!cam.Project(ray, &back) || !((back - raw_px[i]).norm() <= 1e-6)) continue;
    out[i] = Vec2(dst[i].x, dst[i].y);
  }
  return out;
}

cv::Mat RawToRectGrid(const CameraIntrinsics& cam, const Mat3& R_rect, const Mat34& P) {
  TSB_ENSURE(cam.width > 0 && cam.height > 0, DataError, "RawToRectGrid: raw image size {}x{}", cam.width,
             cam.height);
  std::vector<Vec2> raw;
  raw.reserve(static_cast<std::size_t>(cam.width) * cam.height);
  for (int y = 0; y < cam.height; ++y) {
    for (int x = 0; x < cam.width; ++x) raw.emplace_back(x, y);
  }
  const std::vector<Vec2> rect = RawToRectPoints(cam, R_rect, P, raw);
  cv::Mat grid(cam.height, cam.width, CV_64FC2);
  for (int y = 0; y < cam.height; ++y) {
    auto* row = grid.ptr<cv::Vec2d>(y);
    for (int x = 0; x < cam.width; ++x) {
      const Vec2& r = rect[static_cast<std::size_t>(y) * cam.width + x];
      row[x] = cv::Vec2d(r.x(), r.y());
    }
  }
  return grid;
}

RectificationMaps BuildRectificationMaps(const CameraIntrinsics& cam, const Mat3& R_rect, const Mat34& P,
                                         int rect_width, int rect_height) {
  TSB_ENSURE(rect_width > 0 && rect_height > 0, DataError, "BuildRectificationMaps: rectified size {}x{}",
             rect_width, rect_height);
  RectificationMaps m;
  m.raw_width = cam.width;
  m.raw_height = cam.height;
  m.rect_width = rect_width;
  m.rect_height = rect_height;

  // Raw -> rect, NaN outside [0, rect_width-1] x [0, rect_height-1] (the domain of bilinear
  // interpolation on the rectified grid) and where the inversion failed.
  const cv::Mat grid = RawToRectGrid(cam, R_rect, P);
  const std::size_t n = static_cast<std::size_t>(cam.width) * cam.height;
  const float nan_f = std::numeric_limits<float>::quiet_NaN();
  m.raw_to_rect_x.assign(n, nan_f);
  m.raw_to_rect_y.assign(n, nan_f);
  for (int y = 0; y < cam.height; ++y) {
    const auto* row = grid.ptr<cv::Vec2d>(y);
    for (int x = 0; x < cam.width; ++x) {
      const double xr = row[x][0], yr = row[x][1];
      if (!(xr >= 0.0 && xr <= rect_width - 1 && yr >= 0.0 && yr <= rect_height - 1)) continue;
      const std::size_t i = static_cast<std::size_t>(y) * cam.width + x;
      m.raw_to_rect_x[i] = static_cast<float>(xr);
      m.raw_to_rect_y[i] = static_cast<float>(yr);
    }
  }

  // Rect -> raw remap tables (only the 3x3 part of P: the right camera's Tx does not move its own
  // rectified image).
  const Mat3 P3_eigen = P.leftCols<3>();
  const cv::Matx33d P3 = ToCv(P3_eigen);
  const cv::Size size(rect_width, rect_height);
  if (cam.model == DistortionModel::kEquidistant) {
    cv::fisheye::initUndistortRectifyMap(cam.K(), cam.D(), ToCv(R_rect), P3, size, CV_32FC1, m.rect_to_raw_x,
                                         m.rect_to_raw_y);
  } else {
    cv::initUndistortRectifyMap(cam.K(), cam.D(), ToCv(R_rect), P3, size, CV_32FC1, m.rect_to_raw_x,
                                m.rect_to_raw_y);
  }

  // Validity mask as ESVO builds it: remap an all-ones raw image, keep > 0.999.
  const cv::Mat ones(cam.height, cam.width, CV_32FC1, cv::Scalar(1.0f));
  cv::Mat remapped;
  cv::remap(ones, remapped, m.rect_to_raw_x, m.rect_to_raw_y, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0));
  m.valid_mask = remapped > 0.999f;  // CV_8U, 255 / 0
  return m;
}

RectificationMaps BuildLeftMaps(const StereoRig& rig) {
  return BuildRectificationMaps(rig.left, rig.R_rect_left, rig.P_left, rig.rect_width, rig.rect_height);
}

RectificationMaps BuildRightMaps(const StereoRig& rig) {
  return BuildRectificationMaps(rig.right, rig.R_rect_right, rig.P_right, rig.rect_width, rig.rect_height);
}

}  // namespace the_sean
