#include "the_sean/mapping/depth_problem.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "mapping/mapping_fixtures.hpp"
#include "representation/identity_maps.hpp"

namespace the_sean {
namespace {

constexpr int kW = 200, kH = 80;
constexpr double kF = 150.0, kB = 0.1;  // f b = 15 px m

RectifiedCamera Camera() { return RectifiedCamera::FromRig(testing::IdealRig(kW, kH, kF, kB)); }

TEST(DepthProblem, StudentTWeightsAndScale) {
  DepthProblemParams p;
  EXPECT_NEAR(p.StdVar(), std::sqrt(2.1897 / 0.1897) * 16.6397, 1e-9);  // ESVO's Tdist_stdvar 56.53
  EXPECT_NEAR(p.StdVar(), 56.5347, 0.01);
  // Outside the image every weighted residual is sqrt(w(255)) 255 with the prior scale.
  const RectifiedCamera cam = Camera();
  const cv::Mat l = testing::RenderShifted(kW, kH, 0.0);
  DepthProblem dp(p, cam, l, l);
  dp.Set(Vec2(2.0, 40.0), SE3::Identity());
  std::vector<double> f(dp.num_residuals());
  EXPECT_FALSE(dp.Evaluate(0.5, f.data()));
  const double w = (p.nu + 1.0) / (p.nu + std::pow(255.0 / p.scale, 2));
  EXPECT_NEAR(f[0], std::sqrt(w) * 255.0, 1e-12);
  // Right image shifted by exactly f b rho: zero residual at rho.
  const double rho = 0.4;  // 6 px
  const cv::Mat r = testing::RenderShifted(kW, kH, kF * kB * rho);  // the problem keeps references
  DepthProblem shifted(p, cam, l, r);
  shifted.Set(Vec2(100.0, 40.0), SE3::Identity());
  ASSERT_TRUE(shifted.Evaluate(rho, f.data()));
  for (double v : f) EXPECT_NEAR(v, 0.0, 1e-9);
}

TEST(DepthProblem, RefinementRecoversSubpixelInverseDepth) {
  const RectifiedCamera cam = Camera();
  const cv::Mat left = testing::RenderShifted(kW, kH, 0.0);
  for (double d_true : {6.37, 12.81, 21.5}) {
    const cv::Mat right = testing::RenderShifted(kW, kH, d_true);
    DepthProblem dp(DepthProblemParams{}, cam, left, right);
    int n = 0;
    for (double x = 70.3; x < kW - 20; x += 13.0) {
      for (double y = 10.6; y < kH - 10; y += 9.0) {
        dp.Set(Vec2(x, y), SE3::Identity());
        DepthEstimate e;
        const double rho0 = std::round(d_true) / cam.fb;  // integer BM disparity
        ASSERT_TRUE(RefineInverseDepth(dp, rho0, 10, &e)) << x << "," << y;
        EXPECT_NEAR(e.inv_depth * cam.fb, d_true, 0.08) << x << "," << y;
        // sigma^2 = td_stdvar^2 / J^T J with the Jacobian of the weighted residuals near the solution.
        std::vector<double> f0(dp.num_residuals()), f1(dp.num_residuals());
        const double h = 1e-7 * e.inv_depth;
        dp.Evaluate(e.inv_depth, f0.data());
        dp.Evaluate(e.inv_depth + h, f1.data());
        double jj = 0.0;
        for (std::size_t k = 0; k < f0.size(); ++k) jj += std::pow((f1[k] - f0[k]) / h, 2);
        EXPECT_NEAR(e.variance, std::pow(DepthProblemParams{}.StdVar(), 2) / jj, 0.25 * e.variance);
        EXPECT_LE(e.iterations, 10);
        ++n;
      }
    }
    EXPECT_GT(n, 20);
  }
}

TEST(DepthProblem, RefinementUsesTheVirtualView) {
  // The event was seen from a view shifted by tx along x: at inverse depth rho its left-TS pixel is
  // x + f tx rho. The problem is only consistent at the true rho if the warp applies the pose.
  const RectifiedCamera cam = Camera();
  const double d_true = 9.4, rho_true = d_true / cam.fb, tx = 0.03;
  const cv::Mat left = testing::RenderShifted(kW, kH, 0.0);
  const cv::Mat right = testing::RenderShifted(kW, kH, d_true);
  SE3 T_obs_virtual = SE3::Identity();
  T_obs_virtual.translation() = Vec3(tx, 0, 0);
  DepthProblem dp(DepthProblemParams{}, cam, left, right);
  const double x_obs = 101.2;
  dp.Set(Vec2(x_obs - kF * tx * rho_true, 33.4), T_obs_virtual);
  DepthEstimate e;
  ASSERT_TRUE(RefineInverseDepth(dp, 9.0 / cam.fb, 10, &e));
  EXPECT_NEAR(e.inv_depth, rho_true, 0.08 / cam.fb);
}

TEST(DepthProblem, VarianceOnlyEvaluation) {
  const RectifiedCamera cam = Camera();
  const cv::Mat left = testing::RenderShifted(kW, kH, 0.0);
  const cv::Mat right = testing::RenderShifted(kW, kH, 10.0);
  DepthProblemParams p;
  p.patch_width = 9;
  p.patch_height = 5;
  DepthProblem dp(p, cam, left, right);
  dp.Set(Vec2(90.0, 40.0), SE3::Identity());
  const double rho = 10.0 / cam.fb;
  DepthEstimate e;
  EvaluateInverseDepthVariance(dp, rho, &e);
  EXPECT_EQ(e.inv_depth, rho);  // no iteration
  std::vector<double> f1(dp.num_residuals()), f2(dp.num_residuals());
  dp.Evaluate(rho, f1.data());
  dp.Evaluate(1.05 * rho, f2.data());
  double jj = 0, ff = 0;
  for (std::size_t k = 0; k < f1.size(); ++k) {
    jj += std::pow((f2[k] - f1[k]) / (0.05 * rho), 2);
    ff += f1[k] * f1[k];
  }
  EXPECT_NEAR(e.variance, std::pow(p.StdVar(), 2) / jj, 1e-12);
  EXPECT_NEAR(e.residual, ff, 1e-9);
  EXPECT_LT(e.residual, 1e-6);  // exact disparity
}

}  // namespace
}  // namespace the_sean
