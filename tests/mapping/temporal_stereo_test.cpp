#include "the_sean/mapping/temporal_stereo.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "mapping/mapping_fixtures.hpp"
#include "representation/identity_maps.hpp"

namespace the_sean {
namespace {

TEST(TemporalStereo, TriangulatesKnownDepth) {
  const RectifiedCamera cam = RectifiedCamera::FromRig(testing::IdealRig(200, 120, 150.0, 0.1));
  SE3 T_last_now = SE3::Identity();
  T_last_now.translation() = Vec3(0.02, 0.05, -0.01);
  const Vec3 p(0.3, -0.2, 2.5);
  Vec2 a, b;
  ASSERT_TRUE(cam.ProjectLeft(p, &a));
  ASSERT_TRUE(cam.ProjectLeft(T_last_now * p, &b));
  EXPECT_NEAR(TriangulateDepth(cam, T_last_now, a, b), 2.5, 1e-9);
}

TEST(TemporalStereo, MatchesAlongVerticalEpipolarLine) {
  // The camera moved down by 4 cm: a plane at 1 m shifts by f ty / Z = 6 px along v in the past
  // view; horizontal static stereo cannot constrain such near-horizontal edges, temporal can.
  constexpr int W = 200, H = 120;
  const RectifiedCamera cam = RectifiedCamera::FromRig(testing::IdealRig(W, H, 150.0, 0.1));
  const cv::Mat cur = testing::RenderShiftedBy(W, H, [](int, int) { return 0.0; });
  cv::Mat past(H, W, CV_8U);
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x) {
      // Past view: the texture moved by +6 px in v, plus a small perturbation so that the true
      // match is not a perfect one (ESVO2 skips costs <= 1e-5).
      const double v = testing::Texture(x, y - 6.0) + 2.0 * std::sin(1.7 * x + 2.3 * y);
      past.at<uint8_t>(y, x) = static_cast<uint8_t>(std::lround(std::min(255.0, std::max(0.0, v))));
    }
  }
  SE3 T_last_now = SE3::Identity();
  T_last_now.translation() = Vec3(0.0, 0.04, 0.0);
  const cv::Mat mask(H, W, CV_8U, cv::Scalar(255));
  TemporalStereoParams p;
  p.threshold = 0.1;
  int n = 0;
  for (int x = 40; x < W - 40; x += 17) {
    for (int y = 30; y < H - 30; y += 11) {
      TemporalMatch m;
      ASSERT_EQ(MatchTemporal(p, cam, cur, past, mask, T_last_now, Vec2(x, y), &m), BmStatus::kMatched) << x << "," << y;
      EXPECT_EQ(m.x_last, Vec2(x, y + 6));
      EXPECT_NEAR(m.depth, 1.0, 1e-9);
      ++n;
    }
  }
  EXPECT_GT(n, 10);
  // Without motion (pure rotation-free zero baseline) there is no depth to triangulate.
  TemporalMatch m;
  EXPECT_NE(MatchTemporal(p, cam, cur, cur, mask, SE3::Identity(), Vec2(100, 60), &m), BmStatus::kMatched);
}

}  // namespace
}  // namespace the_sean
