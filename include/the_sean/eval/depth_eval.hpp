#pragma once
/// \file
/// Depth accuracy of published maps against exact ground-truth depth (the `map` command,
/// ESVO's MVStereo harness scored on digital twins).
///
/// A map point p (rect_left frame at the map's time) is looked up at the nearest pixel of its
/// projection P_left p in the ground-truth rectified left depth image at the same time; its
/// relative error is |z - z_gt| / z_gt. Points that project outside the image or onto a pixel
/// without surface (z_gt <= 0 or not finite) are counted as unscored. A point is "near a depth
/// edge" if the ground truth within +-edge_radius_px of its pixel has no surface somewhere or
/// jumps by more than 5% between adjacent pixels (where the ground truth is ambiguous to a
/// pixel); statistics are reported for all scored points and, separately, for the others.

#include <opencv2/core.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "the_sean/geometry/se3.hpp"

namespace the_sean {

/// Statistics of relative depth errors.
struct DepthErrorStats {
  int64_t points = 0;          ///< points evaluated (scored ones)
  double median_rel_err = 0;   ///< median |z - z_gt| / z_gt
  double p90_rel_err = 0;      ///< 90th percentile
  double within5_pct = 0;      ///< % of points with error <= 5%
  double within10_pct = 0;     ///< % with error <= 10%
  double outlier_pct = 0;      ///< % with error > 20%
};

/// Statistics (nearest-rank percentiles) of a set of relative errors (reordered in place).
DepthErrorStats ComputeDepthErrorStats(std::vector<double>* rel_err);

/// Per-point errors of one map.
struct DepthPointErrors {
  int64_t points = 0;             ///< map points
  int64_t unscored = 0;           ///< outside the image or without ground truth
  std::vector<double> rel_err;    ///< of the scored points, in map order
  std::vector<uint8_t> near_edge; ///< per scored point
  std::vector<double> z_gt;       ///< per scored point: its ground-truth depth [m]
};

/// Scores points (rect_left frame) against `gt_depth` (CV_32F or CV_64F, metres, rectified left).
DepthPointErrors ScoreDepthPoints(const std::vector<Vec3>& points_cam, const cv::Mat& gt_depth, const Mat34& P_left,
                                  int edge_radius_px = 2);

/// One published map.
struct DepthFrameScore {
  int64_t t_ns = 0;
  int64_t points = 0;     ///< map points
  int64_t unscored = 0;
  DepthErrorStats all;    ///< over all scored points
  DepthErrorStats off_edge;  ///< over scored points not near a depth edge
};

/// Scores of a run: per frame and pooled over all scored points of all frames.
class DepthEvaluation {
 public:
  /// `focal_baseline` (f b [px m]) > 0 adds statistics per ground-truth disparity band f b / z_gt
  /// to the summary (relative depth error grows as 1 / disparity for a fixed matching error).
  explicit DepthEvaluation(int edge_radius_px = 2, double focal_baseline = 0.0)
      : edge_radius_px_(edge_radius_px), fb_(focal_baseline) {}
  /// Scores and records one published map.
  const DepthFrameScore& Add(int64_t t_ns, const std::vector<Vec3>& points_cam, const cv::Mat& gt_depth,
                             const Mat34& P_left);
  const std::vector<DepthFrameScore>& frames() const { return frames_; }
  /// Pooled statistics over every scored point of every frame.
  DepthErrorStats Pooled() const;
  DepthErrorStats PooledOffEdge() const;
  /// CSV "t,points,median_rel_err,p90_rel_err,within5_pct,within10_pct,outlier_pct", one row per frame
  /// (t in seconds, 9 decimals).
  std::string Csv() const;
  /// JSON object: the CSV keys over all frames (points = mean points per map) plus frames,
  /// points_median, points_min, unscored_pct, "off_edge" with the statistics away from depth
  /// edges, and (with a focal baseline) "by_disparity" bands [0,4), [4,8), [8,16), [16,inf) px.
  std::string SummaryJson() const;

 private:
  int edge_radius_px_;
  double fb_;
  std::vector<DepthFrameScore> frames_;
  std::vector<double> all_err_, off_edge_err_, all_disp_;
  int64_t total_points_ = 0, total_unscored_ = 0;
};

}  // namespace the_sean
