#pragma once
/// \file
/// The measurement model of time-surface registration (esvo.md 4.2-4.4), shared by both solvers
/// and the post-solve information evaluation.
///
/// Pose state: T_ref_cur (current rect_left in the reference frame). Increment theta = (c, t),
/// c = Cayley parameters, t = translation [m], applied from the left as in ESVO
/// (RegProblemLM::addMotionUpdate):  T_ref_cur <- G(theta) * T_ref_cur,  G = [R(c) | t],
/// R re-orthonormalised by SVD. The warp of a reference point is therefore
///   p_cur(theta) = T_cur_ref * G(theta)^-1 * p = R_cur_ref * R(c)^T (p - t) + t_cur_ref,
/// and at theta = 0 (R(c) ~ I + 2[c]x):  d p_cur / d theta = R_cur_ref * [ 2[p]x | -I ].
///
/// Residual of point p (reference frame): r = negTS(pi(p_cur)), bilinear, 0 = fresh edge.
/// Jacobian (exact form of esvo.md 4.4, D evaluated at the warped point, not at the reference one):
///   J = g^T * D(p_cur) * R_cur_ref * [ 2[p]x | -I ],  g = (grad_x, grad_y) bilinear at pi(p_cur)
/// (the maps already hold Sobel / 8), D = d pi / d p_cur (2x3) from the rectified P_left.
/// With b = R_cur_ref^T D^T g this is J = [ 2 (b x p)^T | -b^T ].
///
/// Validity (ESVO: invalid -> r = 255, J = 0): the warped point must lie in front of the camera
/// (P row 3 . [p; 1] > 0), inside [border_px, W - 1 - border_px) x [border_px, H - 1 - border_px),
/// and all four pixels of its bilinear support must be set in valid_mask (ESVO tests one mask
/// pixel >= 125 per patch corner; the 1x1 patch makes that the truncated pixel only).

#include <opencv2/core.hpp>

#include <Eigen/Core>

#include "the_sean/geometry/se3.hpp"
#include "the_sean/representation/time_surface.hpp"

namespace the_sean {

using Row6 = Eigen::Matrix<double, 1, 6>;
using Mat23 = Eigen::Matrix<double, 2, 3>;

/// Residual value of a point whose projection is invalid (ESVO RegProblemLM::thread).
inline constexpr double kInvalidResidual = 255.0;

/// T_ref_cur <- [R(c) | t] * T_ref_cur with theta = (c, t); rotation re-orthonormalised (SVD).
SE3 ApplyCayleyIncrement(const SE3& T_ref_cur, const Vec6& theta);

/// ESVO's IRLS weight of the Huber loss: 1 if |r| <= k else k / |r|.
inline double HuberWeight(double r, double k) {
  const double a = r < 0 ? -r : r;
  return a <= k ? 1.0 : k / a;
}
/// Huber loss rho(r) = r^2 (|r| <= k), 2k|r| - k^2 (else); d rho / dr / (2r) = HuberWeight.
inline double HuberLoss(double r, double k) {
  const double a = r < 0 ? -r : r;
  return a <= k ? a * a : 2.0 * k * a - k * k;
}

/// Bilinear sample of a CV_32F image at (u, v); the caller guarantees 0 <= u < cols-1,
/// 0 <= v < rows-1.
inline double Bilinear(const cv::Mat& img, int u0, int v0, double au, double av) {
  const float* r0 = img.ptr<float>(v0) + u0;
  const float* r1 = img.ptr<float>(v0 + 1) + u0;
  return (1.0 - av) * ((1.0 - au) * r0[0] + au * r0[1]) + av * ((1.0 - au) * r1[0] + au * r1[1]);
}

/// What Evaluate computes besides the residual.
enum class Derivatives {
  kNone,         ///< residual only
  kJacobian,     ///< + J
  kSecondOrder,  ///< + J, d uv / d theta and the image Hessian (full_lm's curvature term)
};

/// One point evaluated under one pose.
struct PointEvaluation {
  bool valid = false;
  double r = kInvalidResidual;  ///< negative-TS residual (255 if invalid)
  Vec2 uv = Vec2::Zero();       ///< warped pixel (meaningful if valid)
  Row6 J = Row6::Zero();        ///< d r / d theta at theta = 0 (zero if invalid or not requested)
  /// kSecondOrder only: Ju = d uv / d theta = D R_cur_ref [2[p]x | -I] (J = g^T Ju), and the
  /// image Hessian of negTS at uv, taken as the slopes of the bilinear interpolants of the
  /// gradient maps (symmetrised).
  Eigen::Matrix<double, 2, 6> Ju = Eigen::Matrix<double, 2, 6>::Zero();
  Eigen::Matrix2d Hi = Eigen::Matrix2d::Zero();
};

/// Projection + sampling of the tracking maps. Holds references to the maps and the mask; both
/// must outlive it.
class RegistrationModel {
 public:
  /// valid_mask: CV_8U of the rectified size (nonzero = valid) or empty (all valid).
  RegistrationModel(const Mat34& P, int width, int height, const cv::Mat& valid_mask, int border_px);

  /// Binds the maps of the current observation (CV_32F, rectified size; DataError otherwise).
  void SetMaps(const TrackingMaps& maps);

  /// Projects p_cur with P: false if behind the camera or outside the valid region.
  /// D (optional) = d pi / d p_cur.
  bool Project(const Vec3& p_cur, Vec2* uv, Mat23* D) const;

  /// Residual (and the requested derivatives) of reference point p_ref under
  /// T_cur_ref = (R_cur_ref, t_cur_ref).
  PointEvaluation Evaluate(const Vec3& p_ref, const Mat3& R_cur_ref, const Vec3& t_cur_ref,
                           Derivatives what) const;

  int width() const { return width_; }
  int height() const { return height_; }

 private:
  Mat34 P_;
  int width_, height_;
  cv::Mat valid_mask_;
  int border_px_;
  const cv::Mat* neg_ts_ = nullptr;
  const cv::Mat* grad_x_ = nullptr;
  const cv::Mat* grad_y_ = nullptr;
};

}  // namespace the_sean
