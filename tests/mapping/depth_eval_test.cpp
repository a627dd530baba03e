// Depth evaluation of the `map` command (eval layer; kept with the mapping tests it serves).

#include "the_sean/eval/depth_eval.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace the_sean {
namespace {

Mat34 P() {
  Mat34 p;
  p << 100, 0, 32, 0, 0, 100, 24, 0, 0, 0, 1, 0;
  return p;
}

/// Point seen at pixel (u, v) with depth z.
Vec3 At(double u, double v, double z) { return Vec3((u - 32) / 100 * z, (v - 24) / 100 * z, z); }

TEST(DepthEval, StatisticsOfKnownErrors) {
  std::vector<double> e;
  for (int i = 1; i <= 100; ++i) e.push_back(0.003 * i);  // 0.3% .. 30%
  const DepthErrorStats s = ComputeDepthErrorStats(&e);
  EXPECT_EQ(s.points, 100);
  EXPECT_NEAR(s.median_rel_err, 0.15, 1e-12);  // nearest rank: 50th value
  EXPECT_NEAR(s.p90_rel_err, 0.27, 1e-12);     // 90th value
  EXPECT_NEAR(s.within5_pct, 16.0, 1e-9);      // 0.3% .. 4.8%
  EXPECT_NEAR(s.within10_pct, 33.0, 1e-9);
  EXPECT_NEAR(s.outlier_pct, 34.0, 1e-9);      // > 20%: 20.1% .. 30%
}

TEST(DepthEval, ScoresAgainstNearestPixelAndMasksDepthEdges) {
  // Left half at 2 m, right half at 4 m (a depth edge between columns 31 and 32); row 0 empty.
  cv::Mat gt(48, 64, CV_64F);
  for (int r = 0; r < 48; ++r) {
    for (int c = 0; c < 64; ++c) gt.at<double>(r, c) = r == 0 ? 0.0 : (c < 32 ? 2.0 : 4.0);
  }
  std::vector<Vec3> pts = {
      At(10.2, 20.4, 2.1),   // 5% error, far from the edge
      At(50.4, 30.0, 4.0),   // exact
      At(30.6, 30.0, 2.0),   // rounds to column 31: exact but within 2 px of the edge
      At(32.4, 30.0, 2.0),   // rounds to column 32 (4 m): 50% error, near the edge
      At(10.0, 0.2, 2.0),    // no ground truth (row 0)
      At(80.0, 10.0, 2.0),   // outside the image
      Vec3(0.0, 0.0, -1.0),  // behind the camera
  };
  const DepthPointErrors e = ScoreDepthPoints(pts, gt, P(), 2);
  EXPECT_EQ(e.points, 7);
  EXPECT_EQ(e.unscored, 3);
  ASSERT_EQ(e.rel_err.size(), 4u);
  EXPECT_NEAR(e.rel_err[0], 0.05, 1e-12);
  EXPECT_NEAR(e.rel_err[1], 0.0, 1e-12);
  EXPECT_NEAR(e.rel_err[2], 0.0, 1e-12);
  EXPECT_NEAR(e.rel_err[3], 0.5, 1e-12);
  EXPECT_EQ(e.near_edge, (std::vector<uint8_t>{0, 0, 1, 1}));

  DepthEvaluation eval(2);
  eval.Add(1'500'000'000, pts, gt, P());
  eval.Add(1'550'000'000, {At(10, 10, 2.0)}, gt, P());
  ASSERT_EQ(eval.frames().size(), 2u);
  EXPECT_EQ(eval.frames()[0].points, 7);
  EXPECT_EQ(eval.frames()[0].off_edge.points, 2);
  const DepthErrorStats pooled = eval.Pooled();
  EXPECT_EQ(pooled.points, 5);
  EXPECT_NEAR(pooled.outlier_pct, 20.0, 1e-9);
  EXPECT_EQ(eval.PooledOffEdge().points, 3);
  const std::string csv = eval.Csv();
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "t,points,median_rel_err,p90_rel_err,within5_pct,within10_pct,outlier_pct");
  EXPECT_NE(csv.find("1.500000000,7,"), std::string::npos);
  const std::string json = eval.SummaryJson();
  EXPECT_NE(json.find("\"frames\": 2"), std::string::npos);
  EXPECT_NE(json.find("\"points\": 4.0"), std::string::npos);  // mean points per map
  EXPECT_NE(json.find("\"outlier_pct\": 20.000"), std::string::npos);
}

}  // namespace
}  // namespace the_sean
