#include "the_sean/pipeline/ops_count.hpp"

#include <algorithm>
#include <cmath>

namespace the_sean {

namespace {

// Per-element costs (OPs), derivations in ops_count.hpp.
constexpr double kRawTsPerPixel = 3.0;
constexpr double kBilinear = 8.0;
constexpr double kNegation = 2.0;
constexpr double kSobel = 5.0;
constexpr double kBoxBlur = 6.0;  // running sums 4 + normalise 1 + zero test 1
constexpr double kTrackResidual = 56.0;
constexpr double kTrackJacobian = 73.0;
constexpr double kTrackNormalEquations = 60.0;
constexpr double kTrackSecondOrder = 64.0;
constexpr double kTrackQrPerRow = 72.0;  // 2 n 6^2 / n
constexpr double kTrackSolve = 300.0;
constexpr double kTrackInfoAccumulate = 44.0;  // J^T J upper triangle 21 MAC + r^2
constexpr double kSgmPerPixelDisparity = 52.0;
constexpr double kZnccPerCandidateConst = 15.0;
constexpr double kRefinePerPixel = 26.0;
constexpr double kFusionPerPoint = 150.0;

double MedianOps(int k) {
  if (k <= 1) return 0.0;
  if (k == 3) return 38.0;
  const double n = static_cast<double>(k) * k;
  return n * std::ceil(std::log2(n));
}

/// Block-matching candidates of one event for a disparity range [lo, hi] searched with `step`.
double Candidates(double lo, double hi, int step) {
  if (hi < lo) return 0.0;
  const double s = std::max(step, 1);
  return std::floor((hi - lo) / s) + 1.0 + 2.0 * (s - 1.0);
}

}  // namespace

double TimeSurfaceOps(const TimeSurfaceOptions& o, int raw_width, int raw_height, int rect_width, int rect_height,
                      bool stereo) {
  const double raw_px = static_cast<double>(raw_width) * raw_height;
  const double rect_px = static_cast<double>(rect_width) * rect_height;
  const double median_px = o.mode == TimeSurfaceMode::kEsvo ? raw_px : rect_px;  // ESVO filters before rectifying
  const double per_camera = kRawTsPerPixel * raw_px + MedianOps(o.median_blur_kernel) * median_px + kBilinear * rect_px;
  double tracking_maps = 0.0;
  if (o.mode == TimeSurfaceMode::kEsvo) {
    tracking_maps = (o.tracking_blur_kernel > 1 ? 4.0 * o.tracking_blur_kernel : 0.0) * rect_px;
  } else {
    tracking_maps = kBoxBlur * rect_px;
  }
  tracking_maps += (kNegation + 2.0 * kSobel) * rect_px;
  return per_camera * (stereo ? 2.0 : 1.0) + tracking_maps;
}

double AdaptiveAccumulationOps(int64_t events, int64_t accumulated, int rect_width, int rect_height) {
  return 8.0 * static_cast<double>(events) + 10.0 * static_cast<double>(accumulated) +
         kBilinear * static_cast<double>(rect_width) * rect_height;
}

double TrackingOps(const TrackingOptions& o, const TrackingResult& r) {
  const double n = r.num_points;
  double solve = 0.0;
  if (o.solver == TrackingSolver::kEsvoMiniBatch) {
    const double b = std::min<double>(o.batch_size, n);
    solve = r.evaluations * b * kTrackResidual + r.iterations * b * (kTrackJacobian + kTrackQrPerRow);
  } else {
    const double per_point = kTrackResidual + kTrackJacobian + kTrackNormalEquations +
                             (o.second_order ? kTrackSecondOrder : 0.0);
    solve = r.evaluations * n * per_point;
  }
  solve += r.iterations * kTrackSolve;
  const double info = n * (kTrackResidual + kTrackJacobian + kTrackInfoAccumulate);
  return solve + info;
}

double MappingOps(const MappingOptions& o, const MappingResult& r, bool init, int rect_width, int rect_height,
                  double fb) {
  const double rect_px = static_cast<double>(rect_width) * rect_height;
  if (init) return kSgmPerPixelDisparity * rect_px * o.sgm.num_disparities;
  const double N = static_cast<double>(o.patch_width) * o.patch_height;
  // Effective disparity range from the inverse-depth bounds and the BM bounds (esvo.md 6.3).
  const double lo = std::max<double>(o.bm_min_disparity, std::floor(fb * o.inv_depth_min));
  const double hi = std::min<double>(o.bm_max_disparity, std::ceil(fb * o.inv_depth_max));
  const double cand = Candidates(lo, hi, o.bm_step);
  double ops = r.n_events * (5.0 * N + cand * (6.0 * N + kZnccPerCandidateConst));
  if (o.method == MappingMethod::kEsvo) {
    ops += r.n_bm_matches * o.refine_iterations * 2.0 * kRefinePerPixel * N;
  }
  ops += kFusionPerPoint * (static_cast<double>(r.n_bm_valid) + r.map_size);
  if (o.regularization) {
    const double w = 2.0 * o.regularization_radius + 1.0;
    ops += 3.0 * w * w * r.map_size;
  }
  return ops;
}

}  // namespace the_sean
