#include "the_sean/geometry/camera.hpp"

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include "testing/test_utils.hpp"
#include "the_sean/geometry/calibration_io.hpp"
#include "the_sean/util/rng.hpp"

namespace the_sean {
namespace {

using ::the_sean::testing::SharedData;

StereoRig Rpg() { return LoadEsvoCalibration(SharedData("calib/rpg/left.yaml"), SharedData("calib/rpg/right.yaml")); }
StereoRig Mvsec() {
  return LoadEsvoCalibration(SharedData("calib/mvsec/left.yaml"), SharedData("calib/mvsec/right.yaml"));
}
StereoRig Dsec() { return LoadDsecCamToCam(SharedData("calib/dsec/zurich_city_04_a/cam_to_cam.yaml")); }

struct NamedCamera {
  std::string name;
  CameraIntrinsics cam;
};

// The six raw event cameras of the three real calibrations (radtan: RPG, DSEC; equidistant: MVSEC).
std::vector<NamedCamera> RealCameras() {
  const StereoRig rpg = Rpg(), mvsec = Mvsec(), dsec = Dsec();
  return {{"rpg_left", rpg.left},     {"rpg_right", rpg.right},   {"mvsec_left", mvsec.left},
          {"mvsec_right", mvsec.right}, {"dsec_cam0", dsec.left}, {"dsec_cam3", dsec.right}};
}

TEST(Camera, DistortionModelNames) {
  EXPECT_EQ(EnumAllowed(DistortionModelNames()), "none|radtan|equidistant");
  EXPECT_EQ(EnumFromString(std::string("equidistant"), DistortionModelNames(), "model"),
            DistortionModel::kEquidistant);
  EXPECT_THROW(EnumFromString(std::string("plumb_bob"), DistortionModelNames(), "model"), ConfigError);
}

TEST(Camera, KAndDInOpenCvLayout) {
  CameraIntrinsics c;
  c.fx = 200;
  c.fy = 210;
  c.cx = 170;
  c.cy = 130;
  c.dist = {0.1, -0.2, 0.003, -0.004, 0.05};
  const cv::Matx33d K = c.K();
  EXPECT_EQ(K, cv::Matx33d(200, 0, 170, 0, 210, 130, 0, 0, 1));
  EXPECT_TRUE(c.D().empty());  // kNone
  c.model = DistortionModel::kRadTan;
  cv::Mat D = c.D();
  ASSERT_EQ(D.total(), 5u);
  EXPECT_EQ(D.at<double>(4), 0.05);
  c.model = DistortionModel::kEquidistant;
  D = c.D();
  ASSERT_EQ(D.total(), 4u);
  EXPECT_EQ(D.at<double>(3), -0.004);
}

// Our distortion against OpenCV's own projection (cv::projectPoints / cv::fisheye::projectPoints)
// on random points in front of each real camera: two independent implementations of one model.
TEST(Camera, ProjectMatchesOpenCv) {
  for (const NamedCamera& nc : RealCameras()) {
    const CameraIntrinsics& c = nc.cam;
    Rng rng(7);
    std::vector<cv::Point3d> pts;
    for (int i = 0; i < 2000; ++i) pts.emplace_back(rng.Uniform(-0.8, 0.8), rng.Uniform(-0.6, 0.6), 1.0);
    std::vector<cv::Point2d> cv_px;
    if (c.model == DistortionModel::kEquidistant) {
      cv::fisheye::projectPoints(pts, cv_px, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), c.K(), c.D());
    } else {
      cv::projectPoints(pts, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), c.K(), c.D(), cv_px);
    }
    double max_err = 0;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      Vec2 px;
      ASSERT_TRUE(c.Project(Vec3(pts[i].x, pts[i].y, pts[i].z) * 2.5, &px));
      max_err = std::max(max_err, (px - Vec2(cv_px[i].x, cv_px[i].y)).norm());
    }
    EXPECT_LT(max_err, 1e-9) << nc.name;
  }
}

TEST(Camera, ProjectRejectsPointsBehind) {
  const CameraIntrinsics c = Mvsec().left;
  Vec2 px(-1, -1);
  EXPECT_FALSE(c.Project(Vec3(0.1, 0.1, 0.0), &px));
  EXPECT_FALSE(c.Project(Vec3(0.1, 0.1, -1.0), &px));
  EXPECT_EQ(px, Vec2(-1, -1));
}

// The simulator's per-pixel ray tables: Project must invert UndistortToNormalized on every raw
// pixel of every real camera (both distortion models) to 1e-9 px.
TEST(Camera, ProjectInvertsUndistortOnAllPixels) {
  for (const NamedCamera& nc : RealCameras()) {
    const CameraIntrinsics& c = nc.cam;
    double max_err = 0;
    for (int y = 0; y < c.height; ++y) {
      for (int x = 0; x < c.width; ++x) {
        const Vec2 xn = c.UndistortToNormalized(Vec2(x, y));
        ASSERT_TRUE(xn.allFinite()) << nc.name << " pixel " << x << "," << y;
        Vec2 px;
        ASSERT_TRUE(c.Project(Vec3(xn.x(), xn.y(), 1.0), &px));
        max_err = std::max(max_err, (px - Vec2(x, y)).norm());
      }
    }
    std::cout << nc.name << ": max |Project(Undistort(px)) - px| = " << max_err << " px\n";
    EXPECT_LT(max_err, 1e-9) << nc.name;
  }
}

// Independent check of the inversion: OpenCV's undistortPoints (no R, no P: normalised output)
// with tight criteria agrees with our Newton solution.
TEST(Camera, UndistortMatchesOpenCv) {
  for (const NamedCamera& nc : RealCameras()) {
    const CameraIntrinsics& c = nc.cam;
    std::vector<cv::Point2d> raw, und;
    for (int y = 0; y < c.height; y += 3) {
      for (int x = 0; x < c.width; x += 3) raw.emplace_back(x, y);
    }
    if (c.model == DistortionModel::kEquidistant) {
      cv::fisheye::undistortPoints(raw, und, c.K(), c.D(), cv::noArray(), cv::noArray(),
                                   cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-14));
    } else {
      cv::undistortPoints(raw, und, c.K(), c.D(), cv::noArray(), cv::noArray(),
                          cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 1000, 1e-12));
    }
    double max_err = 0;
    for (std::size_t i = 0; i < raw.size(); ++i) {
      const Vec2 xn = c.UndistortToNormalized(Vec2(raw[i].x, raw[i].y));
      max_err = std::max(max_err, (xn - Vec2(und[i].x, und[i].y)).norm());
    }
    EXPECT_LT(max_err, 1e-11) << nc.name;  // normalised units (~2e-9 px at f = 200)
  }
}

TEST(Camera, NoDistortionIsPlainPinhole) {
  CameraIntrinsics c;
  c.width = 100;
  c.height = 80;
  c.fx = 90;
  c.fy = 95;
  c.cx = 50.5;
  c.cy = 39.5;
  Vec2 px;
  ASSERT_TRUE(c.Project(Vec3(0.2, -0.1, 2.0), &px));
  EXPECT_THAT(px, testing::EigenNear(Vec2(50.5 + 90 * 0.1, 39.5 - 95 * 0.05), 1e-12));
  EXPECT_THAT(c.UndistortToNormalized(px), testing::EigenNear(Vec2(0.1, -0.05), 1e-15));
}

// A radtan polynomial that folds over (k1 = -1: r_d = r (1 - r^2) peaks at r_d = 2 / (3 sqrt 3)
// ~ 0.385) cannot be inverted beyond the fold: NaN, not a wrong ray. (For r_d = 0.5 the cubic does
// have a root, r = -1.19, on the mirrored side with a negative radial factor; it is rejected.)
TEST(Camera, UndistortReportsNonInvertiblePixels) {
  CameraIntrinsics c;
  c.width = 400;
  c.height = 400;
  c.fx = c.fy = 100;
  c.cx = c.cy = 200;
  c.model = DistortionModel::kRadTan;
  c.dist = {-1.0, 0, 0, 0, 0};
  const Vec2 inside = c.UndistortToNormalized(Vec2(200 + 30, 200));  // r_d = 0.30 < 0.385
  ASSERT_TRUE(inside.allFinite());
  EXPECT_NEAR(inside.x() * (1 - inside.squaredNorm()), 0.30, 1e-14);
  EXPECT_FALSE(c.UndistortToNormalized(Vec2(200 + 50, 200)).allFinite());  // r_d = 0.50 > 0.385
  // Equidistant beyond its monotonic range: theta_d(theta) = theta - theta^3 peaks at 0.385 too.
  c.model = DistortionModel::kEquidistant;
  c.dist = {-1.0, 0, 0, 0, 0};
  EXPECT_TRUE(c.UndistortToNormalized(Vec2(200 + 30, 200)).allFinite());
  EXPECT_FALSE(c.UndistortToNormalized(Vec2(200 + 50, 200)).allFinite());
}

}  // namespace
}  // namespace the_sean
