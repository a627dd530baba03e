#pragma once
/// \file
/// Time-surface registration (ESVO tracking, esvo.md section 4): 3D points of the reference map
/// are warped into the current rectified left view and the negative time surface is sampled
/// there (bilinear): r_i = negTS(pi(T_cur_ref * p_i)); the 6-DoF pose minimises the Huber-weighted
/// sum of r_i^2. After the solve, the information of the paper's equation,
/// I_track = trace(J^T J) / sum_i r_i^2 over all sampled points, is evaluated at the final pose.
///
/// Measurement model, increment and validity: registration.hpp. Invalid projections (behind the
/// camera, outside the image minus border_px, or touching the rectification-invalid mask) are
/// handled as in ESVO: r = 255 and J = 0. They therefore add nothing to the normal equations but
/// keep their constant Huber cost in every cost comparison (so a step cannot lower the cost by
/// pushing points out of the image), and in the post-solve evaluation they are among the M
/// measurements of the paper's sum: SSR = sum over all sampled points of r_i^2 with r_i = 255 for
/// invalid ones, trace(J^T J) over all points (zero rows for invalid ones), num_valid reported.
///
/// Solvers (TrackingOptions::solver):
///  - esvo_minibatch (esvo.md 4.5): the sample is cut into floor(N / batch_size) >= 1 batches;
///    iteration k takes batch k mod numBatches (so with 2000 points and batches of 300 the last 200
///    points are never used by the solve, as in ESVO), resets theta = 0, runs Eigen's MINPACK LM
///    minimizeInit + one minimizeOneStep (fresh trust region ||diag(colnorm J) theta|| <= 100,
///    ftol/xtol from the options) on fvec_i = sqrt(w_i) r_i with fjac_i = J_i (Huber weight on the
///    residual only, as ESVO) and composes the step; stops after max_iterations or LM status 2/3.
///  - full_lm: Levenberg-Marquardt on all sampled points: each iteration solves
///    (H + lambda diag(H)) theta = -g with g = sum w_i r_i J_i^T, H = sum w_i J_i^T J_i plus, with
///    second_order, the positive part of sum_{r_i <= k} r_i Ju_i^T Hess(negTS) Ju_i over the Huber
///    inliers (the term Gauss-Newton drops: at the bottom of a blurred TS valley J -> 0 while
///    r > 0, so J^T J alone has almost no curvature there and the Gauss-Newton step overshoots),
///    accepts if the Huber cost sum_i rho(r_i) decreases (Nielsen's lambda update), else retries
///    with a larger lambda (at most 10 times); stops after max_iterations, when no step is
///    accepted, or when an accepted step moves no valid projection by more than min_step_px.
/// The post-solve evaluation (trace, blocks, eigenvalue, SSR) uses the unweighted J_i.
///
/// Sampling: up to max_registration_points points by a partial Fisher-Yates shuffle with an Rng
/// seeded from (seed, reference index, call index) -- on every Track() call when
/// resample_each_call (ESVO re-shuffles in each setProblem), else once per SetReference.
/// Single-threaded; identical inputs and seed give identical results.

#include <cstdint>
#include <string>
#include <vector>

#include "the_sean/geometry/se3.hpp"
#include "the_sean/geometry/stereo_rig.hpp"
#include "the_sean/mapping/mapper.hpp"
#include "the_sean/representation/time_surface.hpp"
#include "the_sean/tracking/registration.hpp"
#include "the_sean/tracking/tracking_options.hpp"

namespace the_sean {

struct TrackingResult {
  bool ok = false;                  ///< solve succeeded (enough valid points, no divergence)
  SE3 T_world_cur = SE3::Identity();
  int iterations = 0;               ///< solver iterations (linearisations) run
  int evaluations = 0;              ///< residual evaluations of a whole batch / sample (cost tests)
  int num_points = 0;               ///< sampled reference points (M of the paper's sum)
  int num_valid = 0;                ///< points projecting inside the valid image at the final pose
  /// sum_i J_i^T J_i over all sampled points at the final pose, unweighted, theta = (c, t) order:
  /// rows/cols 0-2 Cayley parameters (c ~ half the rotation vector), 3-5 translation [m].
  Mat6 JtJ = Mat6::Zero();
  double trace_JtJ = 0.0;           ///< trace of JtJ
  double trace_rot = 0.0;           ///< trace of its rotation (Cayley) block
  double trace_trans = 0.0;         ///< trace of its translation block [1/m^2]
  double min_eigenvalue = 0.0;      ///< smallest eigenvalue of JtJ
  double ssr = 0.0;                 ///< sum_i r_i^2 over all sampled points (invalid: r = 255)
  double ssr_valid = 0.0;           ///< sum_i r_i^2 over the valid points only
  double huber_cost = 0.0;          ///< sum_i rho_Huber(r_i) over all sampled points
  double i_track = 0.0;             ///< trace_JtJ / ssr (paper eq. I_track)
  double mean_residual = 0.0;       ///< mean |r_i| over valid points
};

/// Initial guess for a tracking call at t_ns from the last two tracked poses (MotionPrior):
/// kZero returns T_world_last (ESVO, ESVO2 w/o IMU); kConstantVelocity extrapolates the last
/// relative motion at constant twist, T_world_last * Exp(s * Log(T_world_prev^-1 T_world_last)),
/// s = min(t_ns - t_last_ns, max_extrapolation_ns) / (t_last_ns - t_prev_ns) (no cap for
/// max_extrapolation_ns <= 0); it falls back to T_world_last when t_prev_ns >= t_last_ns (no
/// previous pose). With the cap at one tick, a fixed-rate run (every tick tracked) is unchanged;
/// after skipped ticks only one tick of motion is extrapolated.
SE3 PredictInitialPose(MotionPrior prior, const SE3& T_world_prev, int64_t t_prev_ns, const SE3& T_world_last,
                       int64_t t_last_ns, int64_t t_ns, int64_t max_extrapolation_ns = 0);

class Tracker {
 public:
  Tracker(const TrackingOptions& options, const StereoRig& rig, const cv::Mat& valid_mask, uint64_t seed);
  /// New reference (copied): samples up to max_registration_points points (seeded,
  /// deterministic); with resample_each_call the sample is redrawn on every Track().
  void SetReference(const ReferenceMap& map);
  bool has_reference() const { return has_reference_; }
  int64_t reference_t_ns() const { return ref_t_ns_; }
  /// Registers the current tracking maps starting from T_world_init. ok = false (tracking loss)
  /// when fewer than min_points points were sampled, fewer than min_valid_fraction of them
  /// project validly at the final pose, or the result is non-finite; T_world_cur is then the
  /// last finite estimate (T_world_init if none) and must not be used as a pose.
  /// Throws InternalError without a reference, DataError on maps of the wrong size/type.
  TrackingResult Track(const TrackingMaps& maps, int64_t t_ns, const SE3& T_world_init);
  const TrackingOptions& options() const { return options_; }

 private:
  TrackingOptions options_;
  const StereoRig& rig_;
  cv::Mat valid_mask_;
  uint64_t seed_;
  uint64_t reference_count_ = 0;
  bool has_reference_ = false;
  int64_t ref_t_ns_ = 0;
  SE3 T_world_ref_ = SE3::Identity();
  std::vector<Vec3> points_ref_;   // the whole reference map (finite points)
  std::vector<int> permutation_;   // persistent partial Fisher-Yates state over points_ref_
  std::vector<Vec3> sample_;       // the sampled points (solver order)
  uint64_t calls_since_reference_ = 0;
  RegistrationModel model_;

  void DrawSample(uint64_t stream);
  int SolveMiniBatch(SE3* T_ref_cur, int* evaluations) const;
  int SolveFullLm(SE3* T_ref_cur, int* evaluations) const;
  void EvaluateInformation(const SE3& T_ref_cur, TrackingResult* result) const;
};

}  // namespace the_sean
