#pragma once
/// \file
/// ESVO2 temporal stereo for near-horizontal edges (esvo.md 5.4; ESVO2
/// EventBM::match_an_eventTwoFrames, triangulatePoint, esvo2_Mapping::getReprojection).
///
/// A point of the current left TS is matched against the adaptive-accumulation map of a past
/// observation whose camera is more than distance_from_last_frame away: the epipolar direction
/// is that of the point reprojected at 10 m into the past view, normalised so that
/// max(|dx|, |dy|) = 1; candidates x1 + d (dx, dy) (truncated to integers) for d in [-10, 70]
/// (the upper bound divided by |(dx, dy)| when > 1); rows x cols patches; cost 0.5 (1 - ZNCC),
/// best = smallest cost above 1e-5, accepted iff < 3 threshold. Depth by linear (DLT/SVD)
/// triangulation between the current and the past view, kept in [0.8, 40] m.

#include <opencv2/core.hpp>

#include "the_sean/geometry/se3.hpp"
#include "the_sean/mapping/block_matching.hpp"
#include "the_sean/mapping/depth_fusion.hpp"

namespace the_sean {

struct TemporalStereoParams {
  int patch_rows = 7;      ///< ESVO2 patch_size_X_2
  int patch_cols = 21;     ///< ESVO2 patch_size_Y_2
  double threshold = 0.3;  ///< BM_ZNCC_Threshold (accept <= 3 threshold)
  int min_offset = -10;    ///< [px] along the direction
  int max_offset = 70;
  double min_depth_m = 0.8, max_depth_m = 40.0;
};

struct TemporalMatch {
  Vec2 x_last = Vec2::Zero();  ///< matched pixel in the past view (integer)
  double depth = 0.0;          ///< triangulated depth in the current view [m]
  double cost = 1.0;
};

/// `ts_cur`: current left TS (CV_8U); `aa_last`: past rectified AA map (CV_8U);
/// T_last_now: current rect_left camera -> past rect_left camera.
BmStatus MatchTemporal(const TemporalStereoParams& p, const RectifiedCamera& cam, const cv::Mat& ts_cur,
                       const cv::Mat& aa_last, const cv::Mat& valid_mask, const SE3& T_last_now, const Vec2& x,
                       TemporalMatch* m);

/// DLT triangulation of x_now (current view = identity) and x_last (view T_last_now); returns
/// the depth z in the current view (NaN if degenerate).
double TriangulateDepth(const RectifiedCamera& cam, const SE3& T_last_now, const Vec2& x_now, const Vec2& x_last);

}  // namespace the_sean
