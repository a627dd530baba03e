#pragma once
/// \file
/// Per-event inverse-depth problem (esvo.md 3.4 / 5.5; ESVO core/DepthProblem.cpp,
/// DepthProblemSolver.cpp; ESVO2 DepthProblemSolver::init_single_point).
///
/// Unknown: the inverse depth rho of a left event at rectified pixel x, seen from its virtual
/// view. Warp: p = T_obs_virtual * backproject(x, 1/rho); x1 = P_left p, x2 = P_right p.
/// Residuals r_k = TS_left(x1 + o_k) - TS_right(x2 + o_k) over a w x h patch (bilinear, 0..255);
/// a warp or patch outside the image gives r_k = 255. Student-t IRLS: the scale is re-estimated
/// inside each evaluation, s^2 <- mean_k[ r_k^2 (nu + 1) / (nu + r_k^2 / s^2) ] (r_k != 0 terms)
/// from Tdist_scale^2 until it changes by < 5%, then f_k = sqrt(w_k) r_k with
/// w_k = (nu + 1) / (nu + r_k^2 / s^2).
///
/// Solver (ESVO): a one-parameter Levenberg-Marquardt with MINPACK's trust-region logic (Eigen's
/// unsupported LevenbergMarquardt on NumericalDiff: forward differences with h = sqrt(eps) |rho|,
/// ftol = xtol = 1e-6, maxfev = 3 iterations), at most `max_iterations` steps, stopping at the
/// second "relative error too small" status. sigma_rho^2 = td_stdvar^2 / (J^T J) of the last
/// Jacobian, td_stdvar = sqrt(nu / (nu - 2)) Tdist_scale; residual = |f|^2; rejected if rho <= 0.001.
///
/// Why not Ceres: the problem has one parameter and ~105 residuals whose robust weights are
/// re-estimated inside every evaluation (not a fixed loss), and ESVO's stopping rule (second
/// xtol status) and covariance are those of MINPACK; Ceres would need a Problem, a Solver and
/// a dynamic numeric-diff cost per event, measured ~8x slower per event in
/// tests/benchmarks/mapping_bench.cpp (BM_RefineCeres vs BM_RefineLm), which breaks the 15 ms
/// step budget with 1000 events.

#include <opencv2/core.hpp>

#include <vector>

#include "the_sean/geometry/se3.hpp"
#include "the_sean/mapping/depth_fusion.hpp"

namespace the_sean {

struct DepthProblemParams {
  int patch_width = 15;   ///< odd [px]
  int patch_height = 7;   ///< odd [px]
  double nu = 2.1897;     ///< Student-t dof
  double scale = 16.6397; ///< Student-t scale [TS units]
  /// td_stdvar = sqrt(nu / (nu - 2)) scale: the residual standard deviation of the t-model.
  double StdVar() const;
};

class DepthProblem {
 public:
  /// `ts_left` / `ts_right`: CV_8U rectified TS (possibly smoothed), kept by reference.
  DepthProblem(const DepthProblemParams& params, const RectifiedCamera& cam, const cv::Mat& ts_left,
               const cv::Mat& ts_right);
  /// Sets the event: rectified left pixel and the pose of its virtual view in the TS frame.
  void Set(const Vec2& x_left, const SE3& T_obs_virtual);
  /// Projection of the second image (default P_right: static stereo). ESVO2's temporal problem
  /// uses K [R | t] of T_last_now with the past AA map as the second image.
  void SetSecondView(const Mat34& P2) { P2_ = P2; }
  int num_residuals() const { return params_.patch_width * params_.patch_height; }
  /// Weighted residuals f (size num_residuals()). False if the warp or a patch left the image
  /// (then f_k = sqrt(w(255)) 255 with the prior scale, as ESVO). `sum_sq` (optional):
  /// sum_k f_k^2, summed in increasing k.
  bool Evaluate(double rho, double* f, double* sum_sq = nullptr) const;
  /// Raw residuals r_k = TS_left - TS_right; false if the warp/patch is outside.
  bool RawResiduals(double rho, double* r) const;
  const DepthProblemParams& params() const { return params_; }

 private:
  bool Warp(double rho, Vec2* x1, Vec2* x2) const;
  bool Patch(const cv::Mat& img, const Vec2& x, double* out) const;

  DepthProblemParams params_;
  const RectifiedCamera& cam_;
  const cv::Mat& ts_left_;
  const cv::Mat& ts_right_;
  Mat34 P2_;
  Vec2 x_ = Vec2::Zero();
  Mat3 R_ = Mat3::Identity();
  Vec3 t_ = Vec3::Zero();
  mutable std::vector<double> r_, r2_, hrow_, src_;
};

struct DepthEstimate {
  double inv_depth = 0.0;  ///< rho [1/m]
  double variance = 0.0;   ///< sigma_rho^2 [1/m^2]
  double residual = 0.0;   ///< |f|^2
  int iterations = 0;
  int evaluations = 0;
};

/// ESVO: LM refinement from rho0. False if rho <= 0.001 or the Jacobian vanished.
bool RefineInverseDepth(const DepthProblem& problem, double rho0, int max_iterations, DepthEstimate* out);
/// ESVO2: no iteration; J = (f(1.05 rho) - f(rho)) / (0.05 rho), R = max(|J|, 0.1),
/// sigma^2 = td_stdvar^2 / R^2, residual = |f(rho)|^2.
void EvaluateInverseDepthVariance(const DepthProblem& problem, double rho, DepthEstimate* out);

}  // namespace the_sean
