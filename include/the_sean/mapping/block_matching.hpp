#pragma once
/// \file
/// Block matching of left-TS patches along rectified epipolar lines in the right TS
/// (esvo.md 3.3 ESVO EventBM::match_an_event, 5.3 ESVO2 EventBM::match_an_event2).
///
/// Cost = 0.5 (1 - ZNCC), ZNCC with population statistics of both patches (0 if either patch is
/// constant). The right-patch sums are taken incrementally along the strip (column sums slid by
/// one column per disparity, in integers), so every candidate costs only the cross term; the
/// result is bit-identical to evaluating each patch from scratch.

#include <opencv2/core.hpp>

#include <cmath>
#include <cstdint>

namespace the_sean {

/// 0.5 (1 - ZNCC) of two w x h patches of 8-bit images (top-left corners a and b).
double ZnccCost(const cv::Mat& img_a, int ax, int ay, const cv::Mat& img_b, int bx, int by, int w, int h);
/// ZNCC from integer sums over n pixels (0 if a variance vanishes).
inline double ZnccFromSums(int64_t n, int64_t sa, int64_t saa, int64_t sb, int64_t sbb, int64_t sab) {
  const double var_a = static_cast<double>(n * saa - sa * sa);
  const double var_b = static_cast<double>(n * sbb - sb * sb);
  if (var_a <= 0.0 || var_b <= 0.0) return 0.0;
  return static_cast<double>(n * sab - sa * sb) / std::sqrt(var_a * var_b);
}

struct BlockMatchingParams {
  int patch_width = 15;   ///< odd [px]
  int patch_height = 7;   ///< odd [px]
  int min_disparity = 1;  ///< [px] (esvo; esvo2 searches from 1)
  int max_disparity = 40; ///< [px]
  int step = 1;           ///< coarse search step [px]
  double threshold = 0.1; ///< accept if cost <= threshold (esvo2: <= 1.02 threshold)
  /// Uniqueness test on the cost curve (0 = off, as ESVO/ESVO2): reject the match if some
  /// evaluated disparity more than 1 px away from the best has cost < best / (1 - uniqueness),
  /// i.e. the best cost must be `uniqueness` (fraction) below every other candidate (the
  /// cv::StereoSGBM uniquenessRatio rule on the ZNCC cost).
  double uniqueness = 0.0;
  /// Left-right consistency (-1 = off, as ESVO/ESVO2): the matched right patch is searched back
  /// along the left epipolar line over the same disparity range; reject unless the best left
  /// disparity is within this many px of the forward one.
  int lr_tolerance = -1;
};

/// One left-right correspondence of a rectified left coordinate.
struct BlockMatch {
  float x_left = 0, y_left = 0;  ///< rectified left coordinate (as given)
  int x1 = 0, y1 = 0;            ///< floor of it: the patch centre
  int disparity = 0;             ///< [px], right patch centre at (x1 - disparity, y1)
  double cost = 1.0;             ///< 0.5 (1 - ZNCC) of the best candidate
  /// esvo2: vertex of the parabola through the costs at disparity - 1, disparity, disparity + 1
  /// (offset in [-0.5, 0.5] px added to `disparity`; 0 if a neighbour is invalid or the cost is
  /// not convex there). Used only with MappingOptions::bm_subpixel (not ESVO2).
  double subpixel = 0.0;
};

/// Why a coordinate was not matched (for diagnostics and tests).
enum class BmStatus {
  kMatched,
  kOutside,
  kMasked,
  kBorder,
  kLowInformation,
  kSearchFailed,
  kAboveThreshold,
  kNotUnique,        ///< failed BlockMatchingParams::uniqueness
  kLeftRightFailed,  ///< failed BlockMatchingParams::lr_tolerance
};

class BlockMatcher {
 public:
  explicit BlockMatcher(const BlockMatchingParams& params) : p_(params) {}
  const BlockMatchingParams& params() const { return p_; }

  /// ESVO: exhaustive search d in [min, max] with `step`, ties to the larger disparity; with
  /// step > 1 the coarse minimum needs valid neighbours at +-step, then a step-1 pass around it;
  /// success iff min cost < threshold (strict, per pass) and <= threshold (final).
  BmStatus MatchEsvo(const cv::Mat& ts_left, const cv::Mat& ts_right, const cv::Mat& valid_mask, float xr,
                     float yr, BlockMatch* m) const;
  /// ESVO2 fast static BM: d in [1, min(max, x1 - (w + 1)/2)], coarse every `step` px marking
  /// +-step around candidates with cost <= 1.035 thr, coarse success iff min < 1.03 thr; with
  /// step > 1 a fine pass over the marked disparities, success iff min < 1.02 thr; accept iff
  /// min <= 1.02 thr. Coarse costs use the mean-ratio guard (|m_l - m_r| / m > 5 -> ZNCC 0).
  BmStatus MatchEsvo2(const cv::Mat& ts_left, const cv::Mat& ts_right, const cv::Mat& valid_mask, float xr,
                      float yr, BlockMatch* m) const;

 private:
  /// Common checks and the left-patch sums; false with the status if the coordinate is unusable.
  BmStatus Prepare(const cv::Mat& ts_left, const cv::Mat& valid_mask, float xr, float yr, BlockMatch* m,
                   int64_t* sl, int64_t* sll) const;
  bool PatchInside(int x, int y, int width, int height) const;
  /// Uniqueness and left-right checks of an accepted match (costs[d - d0] of the evaluated
  /// disparities, < 0 = not evaluated); kMatched if both pass or are off.
  BmStatus Verify(const cv::Mat& ts_left, const cv::Mat& ts_right, const BlockMatch& m, const double* costs, int d0,
                  int d1, int search_lo, int search_hi) const;
  BlockMatchingParams p_;
};

}  // namespace the_sean
