#include "the_sean/mapping/block_matching.hpp"

#include <gtest/gtest.h>

#include "mapping/mapping_fixtures.hpp"

namespace the_sean {
namespace {

cv::Mat Patch(std::initializer_list<int> v, int w) {
  cv::Mat m(static_cast<int>(v.size()) / w, w, CV_8U);
  int i = 0;
  for (int x : v) m.at<uint8_t>(i / w, i % w) = static_cast<uint8_t>(x), ++i;
  return m;
}

TEST(Zncc, KnownPatches) {
  const cv::Mat a = Patch({10, 20, 30, 40, 90, 60}, 3);
  // Identical and affine-brightened patches correlate perfectly: cost 0.
  EXPECT_NEAR(ZnccCost(a, 0, 0, a, 0, 0, 3, 2), 0.0, 1e-12);
  const cv::Mat affine = Patch({23, 43, 63, 83, 183, 123}, 3);  // 2a + 3
  EXPECT_NEAR(ZnccCost(a, 0, 0, affine, 0, 0, 3, 2), 0.0, 1e-12);
  // The negative image anti-correlates: cost 1.
  const cv::Mat neg = Patch({245, 235, 225, 215, 165, 195}, 3);
  EXPECT_NEAR(ZnccCost(a, 0, 0, neg, 0, 0, 3, 2), 1.0, 1e-12);
  // A constant patch has no correlation: cost 0.5.
  const cv::Mat flat = Patch({7, 7, 7, 7, 7, 7}, 3);
  EXPECT_NEAR(ZnccCost(a, 0, 0, flat, 0, 0, 3, 2), 0.5, 1e-12);
  // Hand value: [1 2 3] vs [1 3 2]: centred (-1 0 1) and (-1 1 0): cov 1, var 2 and 2 -> ZNCC 0.5.
  EXPECT_NEAR(ZnccCost(Patch({1, 2, 3}, 3), 0, 0, Patch({1, 3, 2}, 3), 0, 0, 3, 1), 0.25, 1e-12);
  // Sub-window addressing.
  const cv::Mat big = Patch({0, 0, 0, 0, 1, 2, 3, 0, 0, 0, 0, 0}, 4);
  EXPECT_NEAR(ZnccCost(big, 0, 1, Patch({1, 2, 3}, 3), 0, 0, 3, 1), 0.0, 1e-12);
}

class BlockMatchingTest : public ::testing::Test {
 protected:
  static constexpr int kW = 160, kH = 60;
  cv::Mat left_ = testing::RenderShifted(kW, kH, 0.0);
  cv::Mat mask_ = cv::Mat(kH, kW, CV_8U, cv::Scalar(255));
};

TEST_F(BlockMatchingTest, RecoversKnownDisparityAllVariants) {
  // With step 3 the coarse grid (1, 4, 7, ...) contains the true disparity; off-grid basins would
  // need a smoother surface than this texture (DSEC's ESVO2 config blurs the TS for that).
  for (auto [step, d_true] : {std::pair{1, 3}, {1, 11}, {1, 27}, {3, 4}, {3, 13}, {3, 28}}) {
    const cv::Mat right = testing::RenderShifted(kW, kH, d_true);
    {
      BlockMatchingParams p;
      p.min_disparity = 1;
      p.max_disparity = 40;
      p.step = step;
      p.threshold = 0.1;
      BlockMatcher bm(p);
      int n = 0, ok_esvo = 0, ok_esvo2 = 0;
      for (int y = 6; y < kH - 6; y += 5) {
        for (int x = 60; x < kW - 10; x += 7) {
          ++n;
          BlockMatch m;
          if (bm.MatchEsvo(left_, right, mask_, x + 0.3f, y + 0.6f, &m) == BmStatus::kMatched) {
            ++ok_esvo;
            EXPECT_EQ(m.disparity, d_true) << x << "," << y << " step " << step;
            EXPECT_EQ(m.x1, x);
            EXPECT_EQ(m.y1, y);
            EXPECT_LT(m.cost, 0.01);
            // The incremental cost equals the direct ZNCC of the two patches.
            EXPECT_DOUBLE_EQ(m.cost, ZnccCost(left_, x - 7, y - 3, right, x - d_true - 7, y - 3, 15, 7));
          }
          if (bm.MatchEsvo2(left_, right, mask_, x + 0.3f, y + 0.6f, &m) == BmStatus::kMatched) {
            ++ok_esvo2;
            EXPECT_EQ(m.disparity, d_true) << x << "," << y << " step " << step;
          }
        }
      }
      EXPECT_EQ(ok_esvo, n) << "d " << d_true << " step " << step;
      EXPECT_EQ(ok_esvo2, n) << "d " << d_true << " step " << step;
    }
  }
}

TEST_F(BlockMatchingTest, Esvo2SubpixelVertexRecoversFractionalDisparity) {
  // Right image shifted by a fractional disparity: the integer match is off by up to 0.5 px,
  // the parabola vertex of the costs at d - 1, d, d + 1 must land much closer.
  for (double d_true : {12.3, 17.7, 25.5}) {
    const cv::Mat right = testing::RenderShifted(kW, kH, d_true);
    BlockMatchingParams p;
    p.min_disparity = 1;
    p.max_disparity = 40;
    p.threshold = 0.2;
    BlockMatcher bm(p);
    double err_int = 0.0, err_sub = 0.0;
    int n = 0;
    for (int y = 6; y < kH - 6; y += 5) {
      for (int x = 60; x < kW - 10; x += 7) {
        BlockMatch m;
        ASSERT_EQ(bm.MatchEsvo2(left_, right, mask_, static_cast<float>(x), static_cast<float>(y), &m),
                  BmStatus::kMatched);
        EXPECT_LE(std::abs(m.subpixel), 0.5);
        err_int += std::abs(m.disparity - d_true);
        err_sub += std::abs(m.disparity + m.subpixel - d_true);
        ++n;
      }
    }
    EXPECT_GT(err_int / n, 0.25) << d_true;
    EXPECT_LT(err_sub / n, 0.12) << d_true;
  }
}

TEST_F(BlockMatchingTest, LeftRightAndUniquenessChecksKeepCleanMatches) {
  // A plain shifted pair: every match is unique and left-right consistent, so the checks must
  // not remove any match or change its disparity.
  const int d_true = 11;
  const cv::Mat right = testing::RenderShifted(kW, kH, d_true);
  BlockMatchingParams p;
  p.min_disparity = 1;
  p.max_disparity = 40;
  p.threshold = 0.1;
  p.uniqueness = 0.1;
  p.lr_tolerance = 1;
  BlockMatcher bm(p);
  for (int y = 6; y < kH - 6; y += 5) {
    for (int x = 60; x < kW - 10; x += 7) {
      BlockMatch m;
      ASSERT_EQ(bm.MatchEsvo(left_, right, mask_, x + 0.3f, y + 0.6f, &m), BmStatus::kMatched) << x << "," << y;
      EXPECT_EQ(m.disparity, d_true);
      ASSERT_EQ(bm.MatchEsvo2(left_, right, mask_, x + 0.3f, y + 0.6f, &m), BmStatus::kMatched) << x << "," << y;
      EXPECT_EQ(m.disparity, d_true);
    }
  }
}

TEST_F(BlockMatchingTest, LeftRightCheckRejectsAmbiguousRightPatch) {
  // The left patch at x = 90 is repeated at x = 120; right = left shifted by d = 8. The forward
  // search from x = 90 finds d = 8 uniquely (the copy would need d = -22), but the right patch
  // at 82 matches the left image at 90 (d' = 8) and at 120 (d' = 38) equally well, and the tie
  // goes to the larger disparity: left-right inconsistent.
  cv::Mat left = left_.clone();
  for (int y = 0; y < kH; ++y) {
    for (int x = 113; x <= 127; ++x) left.at<uint8_t>(y, x) = left.at<uint8_t>(y, x - 30);
  }
  const int d = 8;
  cv::Mat right = cv::Mat::zeros(kH, kW, CV_8U);
  for (int y = 0; y < kH; ++y) {
    for (int x = 0; x + d < kW; ++x) right.at<uint8_t>(y, x) = left.at<uint8_t>(y, x + d);
  }
  BlockMatchingParams p;
  p.min_disparity = 1;
  p.max_disparity = 40;
  p.threshold = 0.1;
  for (int lr : {-1, 1}) {
    p.lr_tolerance = lr;
    BlockMatcher bm(p);
    BlockMatch m;
    const BmStatus expected = lr < 0 ? BmStatus::kMatched : BmStatus::kLeftRightFailed;
    EXPECT_EQ(bm.MatchEsvo(left, right, mask_, 90.0f, 30.0f, &m), expected) << lr;
    EXPECT_EQ(bm.MatchEsvo2(left, right, mask_, 90.0f, 30.0f, &m), expected) << lr;
    if (lr < 0) {
      EXPECT_EQ(m.disparity, d);
    }
  }
}

TEST_F(BlockMatchingTest, UniquenessRejectsRepeatedTexture) {
  // A texture of period 12 px: the costs have equal minima at d and d + 12 in the search range.
  auto periodic = [](int w, int h, int shift) {
    cv::Mat img(h, w, CV_8U);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const int u = ((x + shift) % 12 + 12) % 12;
        img.at<uint8_t>(y, x) = static_cast<uint8_t>(20 + 17 * u + 5 * (y % 3));
      }
    }
    return img;
  };
  const cv::Mat left = periodic(kW, kH, 0), right = periodic(kW, kH, 7);
  BlockMatchingParams p;
  p.min_disparity = 1;
  p.max_disparity = 40;
  p.threshold = 0.1;
  for (double u : {0.0, 0.1}) {
    p.uniqueness = u;
    BlockMatcher bm(p);
    BlockMatch m;
    const BmStatus expected = u > 0.0 ? BmStatus::kNotUnique : BmStatus::kMatched;
    EXPECT_EQ(bm.MatchEsvo(left, right, mask_, 90.0f, 30.0f, &m), expected) << u;
    EXPECT_EQ(bm.MatchEsvo2(left, right, mask_, 90.0f, 30.0f, &m), expected) << u;
  }
}

TEST_F(BlockMatchingTest, RejectsUnusableCoordinates) {
  BlockMatcher bm(BlockMatchingParams{});
  BlockMatch m;
  const cv::Mat right = testing::RenderShifted(kW, kH, 5.0);
  EXPECT_EQ(bm.MatchEsvo(left_, right, mask_, -1.0f, 10.0f, &m), BmStatus::kOutside);
  EXPECT_EQ(bm.MatchEsvo(left_, right, mask_, std::nanf(""), 10.0f, &m), BmStatus::kOutside);
  EXPECT_EQ(bm.MatchEsvo(left_, right, mask_, 80.0f, 2.0f, &m), BmStatus::kBorder);  // patch touches the top row
  cv::Mat mask = mask_.clone();
  mask.at<uint8_t>(30, 80) = 0;
  EXPECT_EQ(bm.MatchEsvo(left_, right, mask, 80.5f, 30.5f, &m), BmStatus::kMasked);
  const cv::Mat empty = cv::Mat::zeros(kH, kW, CV_8U);
  EXPECT_EQ(bm.MatchEsvo(empty, right, mask_, 80.0f, 30.0f, &m), BmStatus::kLowInformation);
  // Unrelated right image: no candidate below the threshold.
  const cv::Mat other = testing::RenderShiftedBy(kW, kH, [](int x, int y) { return 0.7 * y - 0.4 * x; });
  EXPECT_NE(bm.MatchEsvo(left_, other, mask_, 80.0f, 30.0f, &m), BmStatus::kMatched);
}

}  // namespace
}  // namespace the_sean
