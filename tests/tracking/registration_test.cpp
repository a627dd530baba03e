#include "the_sean/tracking/registration.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <cmath>

#include "synthetic_scene.hpp"
#include "testing/test_utils.hpp"
#include "the_sean/util/error.hpp"
#include "the_sean/util/rng.hpp"

namespace the_sean {
namespace {

using testing::MvsecLikeRig;

// Residual of p_ref after the increment theta: the exact warp of registration.hpp.
double ResidualAfter(const RegistrationModel& model, const Vec3& p_ref, const SE3& T_ref_cur, const Vec6& theta,
                     bool* valid) {
  const SE3 T_cur_ref = ApplyCayleyIncrement(T_ref_cur, theta).inverse();
  const PointEvaluation e = model.Evaluate(p_ref, T_cur_ref.linear(), T_cur_ref.translation(), Derivatives::kNone);
  *valid = e.valid;
  return e.r;
}

Row6 CentralDifference(const RegistrationModel& model, const Vec3& p_ref, const SE3& T_ref_cur, const Row6& h,
                       bool* all_valid) {
  Row6 J;
  *all_valid = true;
  for (int k = 0; k < 6; ++k) {
    Vec6 d = Vec6::Zero();
    d(k) = h(k);
    bool v1, v2;
    const double rp = ResidualAfter(model, p_ref, T_ref_cur, d, &v1);
    const double rm = ResidualAfter(model, p_ref, T_ref_cur, -d, &v2);
    *all_valid = *all_valid && v1 && v2;
    J(k) = (rp - rm) / (2.0 * h(k));
  }
  return J;
}

// A relative pose of realistic size between reference and current view.
SE3 SomeTrefCur() {
  return testing::MotionOffset(Vec3(0.3, -1.0, 0.4), 2.5 * M_PI / 180.0, Vec3(0.02, -0.01, 0.015));
}

TEST(ApplyCayleyIncrement, ComposesFromTheLeft) {
  const SE3 T = SomeTrefCur();
  Vec6 theta;
  theta << 0.01, -0.02, 0.005, 0.1, 0.2, -0.3;
  const SE3 G = MakeSE3(CayleyToRotation(theta.head<3>()), theta.tail<3>());
  const SE3 expected = G * T;
  const SE3 got = ApplyCayleyIncrement(T, theta);
  EXPECT_THAT(Mat3(got.linear()), testing::EigenNear(Mat3(expected.linear()), 1e-12));
  EXPECT_THAT(Vec3(got.translation()), testing::EigenNear(Vec3(expected.translation()), 1e-12));
}

// On a negative TS that is affine in (u, v), bilinear interpolation and Sobel / 8 are exact, so
// the analytic Jacobian must equal the numeric derivative of the residual up to FD truncation.
TEST(RegistrationModel, JacobianMatchesCentralDifferencesOnAffineImage) {
  const StereoRig rig = MvsecLikeRig();
  TrackingMaps maps;
  maps.neg_ts.create(rig.rect_height, rig.rect_width, CV_32F);
  for (int v = 0; v < rig.rect_height; ++v)
    for (int u = 0; u < rig.rect_width; ++u) maps.neg_ts.at<float>(v, u) = static_cast<float>(20.0 + 0.37 * u + 0.21 * v);
  cv::Sobel(maps.neg_ts, maps.grad_x, CV_32F, 1, 0, 3, 1.0 / 8.0, 0.0, cv::BORDER_REPLICATE);
  cv::Sobel(maps.neg_ts, maps.grad_y, CV_32F, 0, 1, 3, 1.0 / 8.0, 0.0, cv::BORDER_REPLICATE);
  RegistrationModel model(rig.P_left, rig.rect_width, rig.rect_height, cv::Mat(), 2);
  model.SetMaps(maps);

  const SE3 T_ref_cur = SomeTrefCur();
  const SE3 T_cur_ref = T_ref_cur.inverse();
  const std::vector<Vec3> pts = testing::MakeEdgeScene(rig, 3);
  int checked = 0;
  for (std::size_t i = 0; i < pts.size(); i += 97) {
    const PointEvaluation e = model.Evaluate(pts[i], T_cur_ref.linear(), T_cur_ref.translation(), Derivatives::kJacobian);
    if (!e.valid) continue;
    bool all_valid;
    const Row6 num = CentralDifference(model, pts[i], T_ref_cur, Row6::Constant(1e-6), &all_valid);
    ASSERT_TRUE(all_valid);
    // The pixel values are float: the interpolant's slope carries ~1e-5 relative rounding.
    EXPECT_LT((e.J - num).norm(), 1e-4 * e.J.norm()) << "point " << i << "\n analytic " << e.J << "\n numeric  " << num;
    ++checked;
  }
  EXPECT_GT(checked, 50);
}

// On a rendered negative TS the analytic Jacobian uses the interpolated Sobel / 8 gradient while
// the finite difference differentiates the piecewise-bilinear interpolant; the two differ point by
// point (the bilinear derivative jumps at cell borders, Sobel smooths across 3 px, the valleys
// are only ~3 px wide) but agree in the mean: per column, the least-squares slope of numeric on analytic is ~1 and the correlation
// high. A wrong sign, the factor 2 of the Cayley map, a second division by 8 or swapped columns
// would not pass.
TEST(RegistrationModel, JacobianMatchesCentralDifferencesOnRenderedTs) {
  const StereoRig rig = MvsecLikeRig();
  const std::vector<Vec3> pts = testing::MakeEdgeScene(rig, 5);
  const SE3 T_ref_cur = SomeTrefCur();
  const SE3 T_cur_ref = T_ref_cur.inverse();
  const TrackingMaps maps = testing::RenderNegativeTs(rig, pts, T_cur_ref);
  RegistrationModel model(rig.P_left, rig.rect_width, rig.rect_height, cv::Mat(), 2);
  model.SetMaps(maps);
  // Evaluate off the rendered pose (~1 px) so that the points sit on the slopes of the valleys.
  const SE3 T_eval = ApplyCayleyIncrement(T_ref_cur, (Vec6() << 0.002, -0.001, 0.001, 0.004, 0.003, -0.002).finished());
  const SE3 T_eval_cur_ref = T_eval.inverse();
  std::vector<Row6> ja, jn;
  for (std::size_t i = 0; i < pts.size(); i += 7) {
    const PointEvaluation e = model.Evaluate(pts[i], T_eval_cur_ref.linear(), T_eval_cur_ref.translation(), Derivatives::kJacobian);
    if (!e.valid) continue;
    bool all_valid;
    // Steps that move the projections by ~1 px (f ~ 200 px, depths 1-4 m), so that the difference
    // spans about the same 2 px as the Sobel kernel instead of one bilinear cell.
    const Row6 h = (Row6() << 2.5e-3, 2.5e-3, 2.5e-3, 1e-2, 1e-2, 1.5e-2).finished();
    const Row6 num = CentralDifference(model, pts[i], T_eval, h, &all_valid);
    if (!all_valid) continue;
    ja.push_back(e.J);
    jn.push_back(num);
  }
  ASSERT_GT(ja.size(), 500u);
  for (int k = 0; k < 6; ++k) {
    double aa = 0, nn = 0, an = 0;
    for (std::size_t i = 0; i < ja.size(); ++i) {
      aa += ja[i](k) * ja[i](k);
      nn += jn[i](k) * jn[i](k);
      an += ja[i](k) * jn[i](k);
    }
    EXPECT_NEAR(an / aa, 1.0, 0.1) << "slope, column " << k;
    EXPECT_GT(an / std::sqrt(aa * nn), 0.95) << "correlation, column " << k;
  }
}

// full_lm's curvature term: d uv / d theta against central differences of the projection, and
// the image Hessian on a quadratic negative TS, where Sobel / 8 and the slopes of its bilinear
// interpolant are exact.
TEST(RegistrationModel, SecondOrderTermsOnQuadraticImage) {
  const StereoRig rig = MvsecLikeRig();
  const double a = 0.004, b = -0.003, c = 0.002;  // negTS = 30 + a (u-150)^2 + b (u-150)(v-120) + c (v-120)^2
  TrackingMaps maps;
  maps.neg_ts.create(rig.rect_height, rig.rect_width, CV_32F);
  for (int v = 0; v < rig.rect_height; ++v)
    for (int u = 0; u < rig.rect_width; ++u) {
      const double x = u - 150.0, y = v - 120.0;
      maps.neg_ts.at<float>(v, u) = static_cast<float>(30.0 + a * x * x + b * x * y + c * y * y);
    }
  cv::Sobel(maps.neg_ts, maps.grad_x, CV_32F, 1, 0, 3, 1.0 / 8.0);
  cv::Sobel(maps.neg_ts, maps.grad_y, CV_32F, 0, 1, 3, 1.0 / 8.0);
  RegistrationModel model(rig.P_left, rig.rect_width, rig.rect_height, cv::Mat(), 2);
  model.SetMaps(maps);
  const SE3 T_ref_cur = SomeTrefCur();
  const SE3 T_cur_ref = T_ref_cur.inverse();
  const std::vector<Vec3> pts = testing::MakeEdgeScene(rig, 4);
  int checked = 0;
  for (std::size_t i = 0; i < pts.size(); i += 101) {
    const PointEvaluation e =
        model.Evaluate(pts[i], T_cur_ref.linear(), T_cur_ref.translation(), Derivatives::kSecondOrder);
    if (!e.valid) continue;
    Eigen::Matrix2d expected;
    expected << 2 * a, b, b, 2 * c;
    EXPECT_THAT(e.Hi, testing::EigenNear(expected, 2e-5)) << i;
    Eigen::Matrix<double, 2, 6> num;
    for (int k = 0; k < 6; ++k) {
      Vec6 d = Vec6::Zero();
      d(k) = 1e-6;
      const SE3 Tp = ApplyCayleyIncrement(T_ref_cur, d).inverse(), Tm = ApplyCayleyIncrement(T_ref_cur, -d).inverse();
      const PointEvaluation ep = model.Evaluate(pts[i], Tp.linear(), Tp.translation(), Derivatives::kNone);
      const PointEvaluation em = model.Evaluate(pts[i], Tm.linear(), Tm.translation(), Derivatives::kNone);
      num.col(k) = (ep.uv - em.uv) / 2e-6;
    }
    EXPECT_THAT(e.Ju, testing::EigenNear(num, 1e-6 * e.Ju.norm())) << i;
    // J = g^T Ju.
    const Eigen::RowVector2d g(Bilinear(maps.grad_x, static_cast<int>(e.uv.x()), static_cast<int>(e.uv.y()),
                                        e.uv.x() - std::floor(e.uv.x()), e.uv.y() - std::floor(e.uv.y())),
                               Bilinear(maps.grad_y, static_cast<int>(e.uv.x()), static_cast<int>(e.uv.y()),
                                        e.uv.x() - std::floor(e.uv.x()), e.uv.y() - std::floor(e.uv.y())));
    EXPECT_THAT(e.J, testing::EigenNear(Row6(g * e.Ju), 1e-9 * e.J.norm())) << i;
    ++checked;
  }
  EXPECT_GT(checked, 40);
}

TEST(RegistrationModel, InvalidProjectionsGive255AndZeroJacobian) {
  const StereoRig rig = MvsecLikeRig();
  const std::vector<Vec3> pts = testing::MakeEdgeScene(rig, 9);
  const TrackingMaps maps = testing::RenderNegativeTs(rig, pts, SE3::Identity());
  cv::Mat mask(rig.rect_height, rig.rect_width, CV_8U, cv::Scalar(255));
  mask(cv::Rect(0, 0, 60, rig.rect_height)).setTo(0);  // left strip not seen by the raw sensor
  const int border = 3;
  RegistrationModel model(rig.P_left, rig.rect_width, rig.rect_height, mask, border);
  model.SetMaps(maps);
  const Mat3 I = Mat3::Identity();
  const Vec3 zero = Vec3::Zero();
  auto at_pixel = [&](double u, double v, double z) {
    return Vec3((u - rig.cx()) / rig.fx() * z, (v - rig.cy()) / rig.fy() * z, z);
  };
  // Inside: valid, residual equals the bilinear sample.
  {
    const PointEvaluation e = model.Evaluate(at_pixel(200.25, 100.5, 2.0), I, zero, Derivatives::kJacobian);
    ASSERT_TRUE(e.valid);
    const double expected = 0.5 * (0.75 * maps.neg_ts.at<float>(100, 200) + 0.25 * maps.neg_ts.at<float>(100, 201)) +
                            0.5 * (0.75 * maps.neg_ts.at<float>(101, 200) + 0.25 * maps.neg_ts.at<float>(101, 201));
    EXPECT_NEAR(e.r, expected, 1e-4);
  }
  const std::vector<std::pair<const char*, Vec3>> invalid = {
      {"behind the camera", Vec3(0.1, 0.1, -2.0)},
      {"in the camera centre plane", Vec3(0.1, 0.1, 0.0)},
      {"right of the image", at_pixel(rig.rect_width + 5.0, 100, 2.0)},
      {"inside the right border", at_pixel(rig.rect_width - 1 - border + 0.01, 100, 2.0)},
      {"inside the top border", at_pixel(200, border - 0.01, 2.0)},
      {"in the masked strip", at_pixel(30.0, 100, 2.0)},
      {"bilinear support touching the mask", at_pixel(59.5, 100, 2.0)},
  };
  for (const auto& [what, p] : invalid) {
    const PointEvaluation e = model.Evaluate(p, I, zero, Derivatives::kJacobian);
    EXPECT_FALSE(e.valid) << what;
    EXPECT_EQ(e.r, kInvalidResidual) << what;
    EXPECT_EQ(e.J, Row6::Zero()) << what;
  }
  EXPECT_TRUE(model.Evaluate(at_pixel(60.0, 100, 2.0), I, zero, Derivatives::kNone).valid);
  EXPECT_TRUE(model.Evaluate(at_pixel(200.0, border + 1e-6, 2.0), I, zero, Derivatives::kNone).valid);
  EXPECT_TRUE(model.Evaluate(at_pixel(rig.rect_width - 1 - border - 1e-6, 100.0, 2.0), I, zero, Derivatives::kNone).valid);
}

TEST(RegistrationModel, RejectsMapsOfTheWrongSize) {
  const StereoRig rig = MvsecLikeRig();
  RegistrationModel model(rig.P_left, rig.rect_width, rig.rect_height, cv::Mat(), 1);
  TrackingMaps maps;
  maps.neg_ts = cv::Mat(rig.rect_height, rig.rect_width + 1, CV_32F, cv::Scalar(0));
  maps.grad_x = maps.neg_ts.clone();
  maps.grad_y = maps.neg_ts.clone();
  EXPECT_THROW(model.SetMaps(maps), DataError);
  maps.neg_ts = cv::Mat(rig.rect_height, rig.rect_width, CV_8U, cv::Scalar(0));
  EXPECT_THROW(model.SetMaps(maps), DataError);
  EXPECT_THROW(RegistrationModel(rig.P_left, rig.rect_width, rig.rect_height, cv::Mat(10, 10, CV_8U), 1), DataError);
}

TEST(Huber, WeightAndLossAreConsistent) {
  const double k = 50.0;
  EXPECT_EQ(HuberWeight(30.0, k), 1.0);
  EXPECT_EQ(HuberWeight(50.0, k), 1.0);
  EXPECT_DOUBLE_EQ(HuberWeight(200.0, k), 0.25);
  EXPECT_DOUBLE_EQ(HuberLoss(30.0, k), 900.0);
  EXPECT_DOUBLE_EQ(HuberLoss(200.0, k), 2 * 50 * 200 - 2500);
  // d rho / dr = 2 w r everywhere (IRLS consistency), by central differences.
  for (double r : {10.0, 49.0, 51.0, 120.0, 255.0}) {
    const double h = 1e-4;
    EXPECT_NEAR((HuberLoss(r + h, k) - HuberLoss(r - h, k)) / (2 * h), 2.0 * HuberWeight(r, k) * r, 1e-6) << r;
  }
}

}  // namespace
}  // namespace the_sean
