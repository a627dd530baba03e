// Stereo rig, rectification maps and the calibration loaders/writers, against the real
// calibrations in ../shared/data/calib.

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <iostream>
#include <set>
#include <string>
#include <vector>

#include "testing/test_utils.hpp"
#include "the_sean/geometry/calibration_io.hpp"
#include "the_sean/geometry/stereo_rig.hpp"
#include "the_sean/util/error.hpp"
#include "the_sean/util/fs.hpp"

namespace the_sean {
namespace {

using ::the_sean::testing::SharedData;
using ::the_sean::testing::TempDir;

const std::string kDsec = "calib/dsec/zurich_city_04_a/cam_to_cam.yaml";
const std::string kCamchain = "calib/mvsec/camchain-imucam-indoor_flying.yaml";

StereoRig Rpg() { return LoadEsvoCalibration(SharedData("calib/rpg/left.yaml"), SharedData("calib/rpg/right.yaml")); }
StereoRig Mvsec() {
  return LoadEsvoCalibration(SharedData("calib/mvsec/left.yaml"), SharedData("calib/mvsec/right.yaml"));
}
StereoRig Dsec() { return LoadDsecCamToCam(SharedData(kDsec)); }

// Runs fn, expects a DataError whose message contains every one of `parts`.
void ExpectDataError(const std::function<void()>& fn, const std::vector<std::string>& parts) {
  try {
    fn();
    ADD_FAILURE() << "no DataError thrown";
  } catch (const DataError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    for (const std::string& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << "'" << p << "' not in: " << msg;
  }
}

void WriteYaml(const YAML::Node& n, const std::string& path) {
  YAML::Emitter out;
  out << n;
  WriteFileAtomic(path, std::string(out.c_str()) + "\n");
}

// Max |a - b| over two rigs' numbers, and exact equality of the discrete fields.
void ExpectSameRig(const StereoRig& a, const StereoRig& b, double tol, const std::string& what) {
  auto same_cam = [&](const CameraIntrinsics& x, const CameraIntrinsics& y, const char* side) {
    EXPECT_EQ(x.width, y.width) << what << " " << side;
    EXPECT_EQ(x.height, y.height) << what << " " << side;
    EXPECT_EQ(x.model, y.model) << what << " " << side;
    EXPECT_NEAR(x.fx, y.fx, tol) << what << " " << side;
    EXPECT_NEAR(x.fy, y.fy, tol) << what << " " << side;
    EXPECT_NEAR(x.cx, y.cx, tol) << what << " " << side;
    EXPECT_NEAR(x.cy, y.cy, tol) << what << " " << side;
    for (int i = 0; i < 5; ++i) EXPECT_NEAR(x.dist[i], y.dist[i], tol) << what << " " << side << " dist " << i;
  };
  same_cam(a.left, b.left, "left");
  same_cam(a.right, b.right, "right");
  EXPECT_THAT(a.R_rect_left, testing::EigenNear(b.R_rect_left, tol)) << what;
  EXPECT_THAT(a.R_rect_right, testing::EigenNear(b.R_rect_right, tol)) << what;
  EXPECT_THAT(a.P_left, testing::EigenNear(b.P_left, tol * 1e3)) << what;  // [px], values ~ 1e2..1e3
  EXPECT_THAT(a.P_right, testing::EigenNear(b.P_right, tol * 1e3)) << what;
  EXPECT_THAT(a.T_right_left.matrix(), testing::EigenNear(b.T_right_left.matrix(), tol)) << what;
  EXPECT_EQ(a.rect_width, b.rect_width) << what;
  EXPECT_EQ(a.rect_height, b.rect_height) << what;
}

// ------------------------------------------------------------------------------------------------
// Baselines and rig conventions
// ------------------------------------------------------------------------------------------------

TEST(Calibration, DsecBaselineFromCamToCam) {
  const StereoRig rig = Dsec();
  EXPECT_EQ(rig.source, "dsec");
  EXPECT_EQ(rig.left.width, 640);
  EXPECT_EQ(rig.left.height, 480);
  EXPECT_EQ(rig.left.model, DistortionModel::kRadTan);
  EXPECT_DOUBLE_EQ(rig.left.fx, 553.4686750102932);   // cam0 camera_matrix[0]
  EXPECT_DOUBLE_EQ(rig.left.cy, 216.52092103243012);  // cam0 camera_matrix[3]
  EXPECT_DOUBLE_EQ(rig.right.fy, 551.4454720096484);  // cam3 camera_matrix[1]
  EXPECT_DOUBLE_EQ(rig.right.dist[3], 0.0014552921745527136);
  // Rectified K from camRect0.
  EXPECT_DOUBLE_EQ(rig.fx(), 569.2873535700672);
  EXPECT_DOUBLE_EQ(rig.cx(), 336.2678413391113);
  EXPECT_DOUBLE_EQ(rig.cy(), 222.2889060974121);
  // Baseline 0.599 m; the file's own Q gives 1 / Q[3][2] = 1 / 1.6693566743882104.
  std::cout << "DSEC baseline " << fmt::format("{:.9f}", rig.Baseline()) << " m, t_30 = "
            << rig.T_right_left.translation().transpose() << "\n";
  EXPECT_NEAR(rig.Baseline(), 0.599, 1e-3);
  EXPECT_NEAR(rig.Baseline(), 1.0 / 1.6693566743882104, 1e-9);
  EXPECT_NEAR(rig.P_right(0, 3), -rig.fx() * rig.Baseline(), 1e-9);
  // T_30 = T_32 T_21 T_10: t ~ (-0.599, -0.0049, 0.0016) (datasets.md 1.4).
  EXPECT_NEAR(rig.T_right_left.translation().x(), -0.59901, 1e-5);
  EXPECT_NEAR(rig.T_right_left.translation().y(), -0.00490, 1e-5);
  EXPECT_NEAR(rig.T_right_left.translation().z(), 0.00160, 1e-5);
}

TEST(Calibration, RpgBaselineFromProjection) {
  const StereoRig rig = Rpg();
  EXPECT_EQ(rig.source, "esvo");
  EXPECT_EQ(rig.left.model, DistortionModel::kRadTan);
  EXPECT_EQ(rig.rect_width, 240);
  EXPECT_EQ(rig.rect_height, 180);
  EXPECT_DOUBLE_EQ(rig.left.fx, 196.639);
  EXPECT_DOUBLE_EQ(rig.right.dist[0], -0.346294);
  EXPECT_EQ(rig.right.dist[4], 0.0);  // 4 coefficients in the file
  EXPECT_DOUBLE_EQ(rig.P_right(0, 3), -23.2327);
  const double b = -rig.P_right(0, 3) / rig.P_right(0, 0);
  EXPECT_NEAR(b, 0.148, 1e-4);
  EXPECT_NEAR(rig.Baseline(), b, 1e-12);
  EXPECT_NEAR(rig.FocalBaseline(), 23.2327, 1e-9);
  EXPECT_NEAR(rig.T_right_left.translation().x(), -0.1479883582369969, 1e-15);
}

TEST(Calibration, MvsecEsvoFilesAndCamchainAgree) {
  const StereoRig esvo = Mvsec();
  const StereoRig kalibr = LoadKalibrCamchain(SharedData(kCamchain));
  EXPECT_EQ(kalibr.source, "kalibr");
  EXPECT_EQ(kalibr.left.model, DistortionModel::kEquidistant);
  EXPECT_NEAR(kalibr.Baseline(), 19.941771812941038 / 199.6530123165822, 1e-12);
  EXPECT_NEAR(kalibr.Baseline(), 0.09988, 1e-5);
  // ESVO's upenn/*.yaml carry the same numbers as the Kalibr camchain (datasets.md 2.3); the
  // rotation of T_right_left is re-orthonormalised in both, the rest is read verbatim.
  ExpectSameRig(esvo, kalibr, 1e-15, "mvsec esvo vs camchain");
}

TEST(Calibration, RectLeftPoseIsInverseRectification) {
  const Vec3 p_left(0.3, -0.2, 1.7);
  // MVSEC's R is orthonormal to 1e-16; RPG's 6-digit R only to 9e-7 (R^T is then not its inverse).
  for (const auto& [rig, tol] : {std::pair<StereoRig, double>{Mvsec(), 1e-12}, {Rpg(), 5e-6}}) {
    const Vec3 p_rect = rig.R_rect_left * p_left;
    EXPECT_THAT(Vec3(rig.T_left_rectleft() * p_rect), testing::EigenNear(p_left, tol)) << rig.left.width;
    EXPECT_THAT(rig.T_left_rectleft().translation(), testing::EigenNear(Vec3::Zero(), 0.0));
  }
}

// A point seen by both rectified cameras lies on the same row, with disparity fb / Z: the
// rectification, T_right_left and P are mutually consistent for every real calibration.
TEST(Calibration, RectifiedStereoGeometryIsEpipolar) {
  for (const StereoRig& rig : {Rpg(), Mvsec(), Dsec()}) {
    const Vec3 p_rect_left(0.2, -0.1, 3.0);
    const Vec3 p_left = rig.R_rect_left.transpose() * p_rect_left;
    const Vec3 p_rect_right = rig.R_rect_right * (rig.T_right_left * p_left);
    const Vec3 uvl = rig.P_left.leftCols<3>() * p_rect_left;
    // P_right applied to the left-rectified point (ROS convention) equals the right camera's view.
    const Vec3 uvr = rig.P_right * p_rect_left.homogeneous();
    const Vec3 uvr_direct = rig.P_right.leftCols<3>() * p_rect_right;
    const double tol = 2e-3;  // px: the RPG file prints 6 digits
    EXPECT_NEAR(uvr.x() / uvr.z(), uvr_direct.x() / uvr_direct.z(), tol) << rig.source;
    EXPECT_NEAR(uvr.y() / uvr.z(), uvr_direct.y() / uvr_direct.z(), tol) << rig.source;
    EXPECT_NEAR(uvl.y() / uvl.z(), uvr.y() / uvr.z(), 1e-9) << rig.source;
    EXPECT_NEAR(uvl.x() / uvl.z() - uvr.x() / uvr.z(), rig.P_left(0, 0) * rig.Baseline() / 3.0, 1e-9) << rig.source;
  }
}

TEST(Calibration, ValidateRejectsInconsistentRigs) {
  const StereoRig good = Dsec();
  EXPECT_NO_THROW(good.Validate("good"));
  {
    StereoRig r = good;
    r.R_rect_right = ExpSO3(Vec3(0.0, 0.0, 0.01)) * r.R_rect_right;  // 0.57 deg: rows no longer aligned
    ExpectDataError([&] { r.Validate("rig_a"); }, {"rig_a", "not parallel"});
  }
  {
    StereoRig r = good;
    r.P_right(0, 3) *= 1.01;  // baseline 1% off |t|
    ExpectDataError([&] { r.Validate("rig_b"); }, {"rig_b", "baseline"});
  }
  {
    StereoRig r = good;
    r.P_right(1, 3) = 5.0;
    ExpectDataError([&] { r.Validate("rig_c"); }, {"rig_c", "P(0,3)"});
  }
  {
    StereoRig r = good;
    r.right.cx = 700;
    ExpectDataError([&] { r.Validate("rig_d"); }, {"rig_d", "principal point"});
  }
  {
    StereoRig r = good;
    r.R_rect_left(0, 0) += 1e-3;
    ExpectDataError([&] { r.Validate("rig_e"); }, {"rig_e", "left rectification matrix"});
  }
  {
    // A 100000 px wide sensor used to reach OpenCV's remap (sizes < 2^15) after minutes of LUT work.
    StereoRig r = good;
    r.left.width = 100000;
    r.left.cx = 50000;
    ExpectDataError([&] { r.Validate("rig_f"); }, {"rig_f", "left camera has image size 100000x", "1..8192"});
  }
}

// ------------------------------------------------------------------------------------------------
// Rectification maps
// ------------------------------------------------------------------------------------------------

// The MVSEC LUTs cover the whole raw image (no NaN or other sentinel; 5.7k-5.9k entries per map are
// negative, i.e. outside the rectified image) and are printed with 4 decimals (rounding <= 5e-5 px),
// so the unclipped raw->rect grid is compared on every pixel.
//
// They were generated with OpenCV 3.x's cv::fisheye::undistortPoints, which inverts theta_d(theta)
// by 10 fixed-point steps theta <- theta_d / (1 + k1 theta^2 + k2 theta^4 + k3 theta^6 + k4 theta^8)
// instead of iterating to convergence. LegacyMvsecMap re-implements that solver (from OpenCV 3.4's
// fisheye.cpp) to show that it reproduces all four maps to their print rounding.
cv::Mat LegacyMvsecMap(const CameraIntrinsics& c, const Mat3& R, const Mat34& P) {
  const Mat3 RR = P.leftCols<3>() * R;
  cv::Mat out(c.height, c.width, CV_64FC2);
  for (int y = 0; y < c.height; ++y) {
    for (int x = 0; x < c.width; ++x) {
      const double px = (x - c.cx) / c.fx, py = (y - c.cy) / c.fy;
      const double theta_d = std::sqrt(px * px + py * py);
      double theta = theta_d;
      for (int j = 0; j < 10; ++j) {
        const double t2 = theta * theta, t4 = t2 * t2, t6 = t4 * t2, t8 = t6 * t2;
        theta = theta_d / (1 + c.dist[0] * t2 + c.dist[1] * t4 + c.dist[2] * t6 + c.dist[3] * t8);
      }
      const double scale = std::tan(theta) / theta_d;
      const Vec3 q = RR * Vec3(px * scale, py * scale, 1.0);
      out.at<cv::Vec2d>(y, x) = cv::Vec2d(q.x() / q.z(), q.y() / q.z());
    }
  }
  return out;
}

// Max-norm difference of two grids per pixel (NaN counts as infinite).
cv::Mat GridError(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat e(a.rows, a.cols, CV_64FC1);
  for (int y = 0; y < a.rows; ++y) {
    for (int x = 0; x < a.cols; ++x) {
      const cv::Vec2d p = a.at<cv::Vec2d>(y, x), q = b.at<cv::Vec2d>(y, x);
      const double d = std::max(std::abs(p[0] - q[0]), std::abs(p[1] - q[1]));
      e.at<double>(y, x) = std::isnan(d) ? INFINITY : d;
    }
  }
  return e;
}

cv::Mat ShippedMvsecMap(const std::string& side) {
  const cv::Mat lx = LoadMvsecLutText(SharedData("calib/mvsec/indoor_flying_" + side + "_x_map.txt"), 346, 260);
  const cv::Mat ly = LoadMvsecLutText(SharedData("calib/mvsec/indoor_flying_" + side + "_y_map.txt"), 346, 260);
  cv::Mat m;
  cv::merge(std::vector<cv::Mat>{lx, ly}, m);
  return m;
}

double MaxOf(const cv::Mat& e) {
  double mx = 0;
  cv::minMaxLoc(e, nullptr, &mx);
  return mx;
}

TEST(Rectification, MvsecShippedLutIsOpenCv3FisheyeSolver) {
  const StereoRig rig = Mvsec();
  const double el = MaxOf(GridError(LegacyMvsecMap(rig.left, rig.R_rect_left, rig.P_left), ShippedMvsecMap("left")));
  const double er =
      MaxOf(GridError(LegacyMvsecMap(rig.right, rig.R_rect_right, rig.P_right), ShippedMvsecMap("right")));
  std::cout << "MVSEC LUT vs OpenCV-3 fisheye solver (10 fixed-point steps): max error left " << el << " px, right "
            << er << " px\n";
  EXPECT_LE(el, 5.01e-5);  // = the 4-decimal print rounding
  EXPECT_LE(er, 5.01e-5);
}

// Our LUT (converged solver) against the shipped maps on all 346 x 260 pixels: < 0.01 px on every
// pixel where the shipped map is itself within 0.01 px of the converged solution. Measured: left
// < 0.01 px everywhere; right: 6 pixels of the bottom-left corner differ by up to 0.023 px, exactly
// the shipped solver's truncation error there (its 10 fixed-point steps have not converged).
void CheckMvsecLut(const StereoRig& rig, const std::string& what) {
  struct Side {
    std::string name;
    const CameraIntrinsics& cam;
    const Mat3& R;
    const Mat34& P;
  };
  constexpr double kPrint = 5.0e-5 + 1e-9;  // 4-decimal rounding of the text maps
  for (const Side& s : {Side{"left", rig.left, rig.R_rect_left, rig.P_left},
                        Side{"right", rig.right, rig.R_rect_right, rig.P_right}}) {
    const cv::Mat ours = RawToRectGrid(s.cam, s.R, s.P);
    ASSERT_EQ(ours.size(), cv::Size(346, 260));
    const cv::Mat e_shipped = GridError(ours, ShippedMvsecMap(s.name));
    const cv::Mat e_legacy = GridError(ours, LegacyMvsecMap(s.cam, s.R, s.P));  // shipped map's own error
    int above = 0, above_unexplained = 0, unexplained = 0;
    double max_converged_region = 0;
    for (int y = 0; y < 260; ++y) {
      for (int x = 0; x < 346; ++x) {
        const double es = e_shipped.at<double>(y, x), el = e_legacy.at<double>(y, x);
        if (es >= 0.01) ++above;
        if (es >= 0.01 && el < 0.01 - kPrint) ++above_unexplained;
        if (!(es <= el + kPrint)) ++unexplained;
        if (el < 1e-6) max_converged_region = std::max(max_converged_region, es);
      }
    }
    std::cout << what << " " << s.name << ": max |LUT - shipped map| = " << MaxOf(e_shipped) << " px over "
              << 346 * 260 << " px (" << above << " px >= 0.01 px); where the shipped solver converged: "
              << max_converged_region << " px; shipped solver's own max error " << MaxOf(e_legacy) << " px\n";
    EXPECT_EQ(above_unexplained, 0) << what << " " << s.name;
    EXPECT_EQ(unexplained, 0) << what << " " << s.name;
    EXPECT_LE(max_converged_region, kPrint + 1e-6) << what << " " << s.name;
    if (s.name == "left") {
      EXPECT_LT(MaxOf(e_shipped), 0.01) << what;
    }
  }
}

TEST(Rectification, MvsecLutReproducedFromEsvoYaml) { CheckMvsecLut(Mvsec(), "left/right.yaml"); }

TEST(Rectification, MvsecLutReproducedFromCamchain) {
  CheckMvsecLut(LoadKalibrCamchain(SharedData(kCamchain)), "camchain");
}

// raw_to_rect is the unclipped grid inside [0, w-1] x [0, h-1] and NaN outside.
TEST(Rectification, RawToRectLutIsClippedGrid) {
  const StereoRig rig = Mvsec();
  const RectificationMaps m = BuildLeftMaps(rig);
  const cv::Mat grid = RawToRectGrid(rig.left, rig.R_rect_left, rig.P_left);
  ASSERT_EQ(m.raw_to_rect_x.size(), 346u * 260u);
  int inside = 0, outside = 0;
  for (int y = 0; y < 260; ++y) {
    for (int x = 0; x < 346; ++x) {
      const cv::Vec2d g = grid.at<cv::Vec2d>(y, x);
      float xr, yr;
      const bool ok = m.RawToRect(x, y, &xr, &yr);
      const bool in = g[0] >= 0 && g[0] <= 345 && g[1] >= 0 && g[1] <= 259;
      ASSERT_EQ(ok, in) << x << "," << y;
      if (ok) {
        EXPECT_NEAR(xr, g[0], 1e-4);
        EXPECT_NEAR(yr, g[1], 1e-4);
        ++inside;
      } else {
        EXPECT_TRUE(std::isnan(yr));
        ++outside;
      }
    }
  }
  EXPECT_GT(inside, 0);
  EXPECT_GT(outside, 0);  // the LUT's negative entries
}

// rect->raw (initUndistortRectifyMap) and raw->rect (undistortPoints) invert each other inside the
// valid mask, and the mask is exactly where the rect->raw map lands on the raw sensor.
void CheckMutualInverse(const CameraIntrinsics& cam, const Mat3& R, const Mat34& P, const StereoRig& rig,
                        const std::string& name) {
  const RectificationMaps m = BuildRectificationMaps(cam, R, P, rig.rect_width, rig.rect_height);
  ASSERT_EQ(m.rect_to_raw_x.type(), CV_32FC1);
  ASSERT_EQ(m.valid_mask.type(), CV_8UC1);
  ASSERT_EQ(m.valid_mask.size(), cv::Size(rig.rect_width, rig.rect_height));
  std::vector<Vec2> raw;
  std::vector<Vec2> rect;
  int mask_mismatch = 0;
  for (int v = 0; v < rig.rect_height; ++v) {
    for (int u = 0; u < rig.rect_width; ++u) {
      const double mx = m.rect_to_raw_x.at<float>(v, u), my = m.rect_to_raw_y.at<float>(v, u);
      const bool valid = m.valid_mask.at<uint8_t>(v, u) == 255;
      // cv::remap quantises map coordinates to 1/32 px; away from that band the mask is exact.
      const double margin = 1.0 / 16;
      const bool surely_in = mx >= margin && mx <= cam.width - 1 - margin && my >= margin && my <= cam.height - 1 - margin;
      const bool surely_out = mx < -margin || mx > cam.width - 1 + margin || my < -margin || my > cam.height - 1 + margin;
      if ((surely_in && !valid) || (surely_out && valid)) ++mask_mismatch;
      if (!valid) continue;
      raw.emplace_back(mx, my);
      rect.emplace_back(u, v);
    }
  }
  EXPECT_EQ(mask_mismatch, 0) << name;
  ASSERT_GT(raw.size(), rect.size() / 2) << name;
  const std::vector<Vec2> back = RawToRectPoints(cam, R, P, raw);
  double max_err = 0;
  for (std::size_t i = 0; i < raw.size(); ++i) {
    const double e = (back[i] - rect[i]).norm();
    max_err = std::max(max_err, std::isnan(e) ? INFINITY : e);
  }
  // The LUT direction: raw integer pixel -> raw_to_rect -> bilinear rect_to_raw -> raw pixel, for
  // LUT entries whose four rectified neighbours are valid. Exact bilinear interpolation in double
  // (cv::remap would quantise the position to 1/32 px).
  double max_lut_err = 0;
  int n_lut = 0;
  for (int y = 0; y < cam.height; ++y) {
    for (int x = 0; x < cam.width; ++x) {
      float xr_f, yr_f;
      if (!m.RawToRect(x, y, &xr_f, &yr_f)) continue;
      const double xr = xr_f, yr = yr_f;
      const int u0 = static_cast<int>(std::floor(xr)), v0 = static_cast<int>(std::floor(yr));
      const int u1 = std::min(u0 + 1, rig.rect_width - 1), v1 = std::min(v0 + 1, rig.rect_height - 1);
      if (!(m.valid_mask.at<uint8_t>(v0, u0) && m.valid_mask.at<uint8_t>(v0, u1) && m.valid_mask.at<uint8_t>(v1, u0) &&
            m.valid_mask.at<uint8_t>(v1, u1))) {
        continue;
      }
      const double a = xr - u0, b = yr - v0;
      auto bil = [&](const cv::Mat& map) {
        return (1 - a) * (1 - b) * map.at<float>(v0, u0) + a * (1 - b) * map.at<float>(v0, u1) +
               (1 - a) * b * map.at<float>(v1, u0) + a * b * map.at<float>(v1, u1);
      };
      max_lut_err = std::max(max_lut_err, (Vec2(bil(m.rect_to_raw_x), bil(m.rect_to_raw_y)) - Vec2(x, y)).norm());
      ++n_lut;
    }
  }
  EXPECT_GT(n_lut, cam.width * cam.height / 2) << name;
  std::cout << name << ": valid " << raw.size() << "/" << rig.rect_width * rig.rect_height
            << " rect px; max |raw->rect(rect->raw(u,v)) - (u,v)| = " << max_err
            << " px; max |bilinear rect->raw(LUT(x,y)) - (x,y)| = " << max_lut_err << " px\n";
  EXPECT_LT(max_err, 1e-3) << name;
  EXPECT_LT(max_lut_err, 1e-2) << name;  // bounded by the map's curvature over one pixel, see report
}

void CheckMutualInverse(const StereoRig& rig, const std::string& name) {
  CheckMutualInverse(rig.left, rig.R_rect_left, rig.P_left, rig, name + "_left");
  CheckMutualInverse(rig.right, rig.R_rect_right, rig.P_right, rig, name + "_right");
}

TEST(Rectification, MapsMutuallyInverseRpg) { CheckMutualInverse(Rpg(), "rpg"); }
TEST(Rectification, MapsMutuallyInverseMvsec) { CheckMutualInverse(Mvsec(), "mvsec"); }
TEST(Rectification, MapsMutuallyInverseDsec) { CheckMutualInverse(Dsec(), "dsec"); }

// Raw->rect agrees with our own Newton inversion: rect = P3 R_rect undistort(raw).
TEST(Rectification, RawToRectMatchesCameraModel) {
  for (const StereoRig& rig : {Rpg(), Mvsec(), Dsec()}) {
    const cv::Mat grid = RawToRectGrid(rig.right, rig.R_rect_right, rig.P_right);
    double max_err = 0;
    for (int y = 0; y < rig.right.height; y += 2) {
      for (int x = 0; x < rig.right.width; x += 2) {
        const Vec2 xn = rig.right.UndistortToNormalized(Vec2(x, y));
        const Vec3 q = rig.P_right.leftCols<3>() * (rig.R_rect_right * xn.homogeneous());
        const cv::Vec2d g = grid.at<cv::Vec2d>(y, x);
        max_err = std::max(max_err, (Vec2(g[0], g[1]) - q.hnormalized()).norm());
      }
    }
    EXPECT_LT(max_err, 1e-6) << rig.source;
  }
}

TEST(Rectification, RawToRectPointsMarksFailures) {
  // Beyond the fold of a k1 = -1 radtan no undistorted ray reproduces the pixel.
  CameraIntrinsics c;
  c.width = 400;
  c.height = 400;
  c.fx = c.fy = 100;
  c.cx = c.cy = 200;
  c.model = DistortionModel::kRadTan;
  c.dist = {-1.0, 0, 0, 0, 0};
  Mat34 P;
  P << 100, 0, 200, 0, 0, 100, 200, 0, 0, 0, 1, 0;
  const std::vector<Vec2> out = RawToRectPoints(c, Mat3::Identity(), P, {Vec2(230, 200), Vec2(250, 200)});
  EXPECT_TRUE(out[0].allFinite());
  EXPECT_FALSE(out[1].allFinite());
}

// ------------------------------------------------------------------------------------------------
// Loader errors
// ------------------------------------------------------------------------------------------------

TEST(CalibrationErrors, MissingFile) {
  TempDir dir;
  ExpectDataError([&] { LoadEsvoCalibration(dir / "nope.yaml", SharedData("calib/rpg/right.yaml")); },
                  {"nope.yaml", "not found"});
  ExpectDataError([&] { LoadDsecCamToCam(dir / "cam_to_cam.yaml"); }, {"cam_to_cam.yaml"});
  ExpectDataError([&] { LoadKalibrCamchain(dir / "camchain.yaml"); }, {"camchain.yaml"});
  ExpectDataError([&] { LoadMvsecLutText(dir / "lut.txt", 346, 260); }, {"lut.txt"});
  EXPECT_THROW(LoadDsecCamToCam(dir / "cam_to_cam.yaml"), IoError);
}

TEST(CalibrationErrors, EsvoMissingKeys) {
  TempDir dir;
  for (const std::string key : {"projection_matrix", "rectification_matrix", "camera_matrix", "distortion_model",
                                "distortion_coefficients", "image_width", "T_right_left"}) {
    YAML::Node n = YAML::LoadFile(SharedData("calib/rpg/left.yaml"));
    n.remove(key);
    const std::string path = dir / ("left_no_" + key + ".yaml");
    WriteYaml(n, path);
    ExpectDataError([&] { LoadEsvoCalibration(path, SharedData("calib/rpg/right.yaml")); }, {path, key});
  }
}

TEST(CalibrationErrors, EsvoWrongMatrixSizes) {
  TempDir dir;
  const std::string right = SharedData("calib/rpg/right.yaml");
  {
    YAML::Node n = YAML::LoadFile(SharedData("calib/rpg/left.yaml"));
    n["camera_matrix"]["data"].remove(8);  // 8 numbers for a 3x3
    WriteYaml(n, dir / "k8.yaml");
    ExpectDataError([&] { LoadEsvoCalibration(dir / "k8.yaml", right); }, {"k8.yaml", "camera_matrix", "8"});
  }
  {
    YAML::Node n = YAML::LoadFile(SharedData("calib/rpg/left.yaml"));
    n["projection_matrix"]["cols"] = 3;
    WriteYaml(n, dir / "p33.yaml");
    ExpectDataError([&] { LoadEsvoCalibration(dir / "p33.yaml", right); }, {"p33.yaml", "projection_matrix", "3x3"});
  }
  {
    // ESVO2's DSEC files list only 9 numbers for the 3x4 T_right_left.
    YAML::Node n = YAML::LoadFile(SharedData("calib/rpg/left.yaml"));
    YAML::Node data = n["T_right_left"]["data"];
    for (int i = 0; i < 3; ++i) data.remove(data.size() - 1);
    WriteYaml(n, dir / "t9.yaml");
    ExpectDataError([&] { LoadEsvoCalibration(dir / "t9.yaml", right); }, {"t9.yaml", "T_right_left", "9", "ESVO2"});
  }
  {
    YAML::Node n = YAML::LoadFile(SharedData("calib/mvsec/left.yaml"));
    n["distortion_coefficients"]["data"].push_back(0.0);
    n["distortion_coefficients"]["cols"] = 5;
    WriteYaml(n, dir / "d5.yaml");
    ExpectDataError([&] { LoadEsvoCalibration(dir / "d5.yaml", SharedData("calib/mvsec/right.yaml")); },
                    {"d5.yaml", "distortion_coefficients", "equidistant"});
  }
  {
    // right.yaml may repeat T_right_left (ESVO's files do); a different one is an error.
    YAML::Node n = YAML::LoadFile(right);
    n["T_right_left"]["data"][3] = -0.2;
    WriteYaml(n, dir / "right_t.yaml");
    ExpectDataError([&] { LoadEsvoCalibration(SharedData("calib/rpg/left.yaml"), dir / "right_t.yaml"); },
                    {"right_t.yaml", "T_right_left", "differs"});
  }
  {
    YAML::Node n = YAML::LoadFile(SharedData("calib/rpg/left.yaml"));
    n["distortion_model"] = "rational_polynomial";
    WriteYaml(n, dir / "model.yaml");
    ExpectDataError([&] { LoadEsvoCalibration(dir / "model.yaml", right); },
                    {"model.yaml", "distortion_model", "plumb_bob|equidistant"});
  }
  {
    YAML::Node n = YAML::LoadFile(SharedData("calib/rpg/left.yaml"));
    n["camera_matrix"]["data"][0] = "abc";
    WriteYaml(n, dir / "nan.yaml");
    ExpectDataError([&] { LoadEsvoCalibration(dir / "nan.yaml", right); }, {"nan.yaml", "camera_matrix.data[0]"});
  }
}

// ESVO's own DSEC files carry a corrupt T_right_left rotation (row 3 repeats -0.0187153; max
// |R R^T - I| = 0.023): reported, never silently orthonormalised.
TEST(CalibrationErrors, EsvoDsecFilesHaveCorruptRotation) {
  ExpectDataError(
      [&] {
        LoadEsvoCalibration(SharedData("calib/dsec/zurich_city_04_a/esvo_left.yaml"),
                            SharedData("calib/dsec/zurich_city_04_a/esvo_right.yaml"));
      },
      {"esvo_left.yaml", "T_right_left", "not a rotation"});
}

TEST(CalibrationErrors, DsecMissingAndMalformedKeys) {
  TempDir dir;
  struct Case {
    std::string name;
    std::function<void(YAML::Node&)> edit;
    std::vector<std::string> expect;
  };
  const std::vector<Case> cases = {
      {"no_camrect3", [](YAML::Node& n) { n["intrinsics"].remove("camRect3"); }, {"intrinsics.camRect3"}},
      {"no_t21", [](YAML::Node& n) { n["extrinsics"].remove("T_21"); }, {"extrinsics.T_21"}},
      {"no_rrect3", [](YAML::Node& n) { n["extrinsics"].remove("R_rect3"); }, {"extrinsics.R_rect3"}},
      {"k3", [](YAML::Node& n) { n["intrinsics"]["cam0"]["camera_matrix"].remove(3); },
       {"intrinsics.cam0.camera_matrix", "4 numbers"}},
      {"t32_3rows", [](YAML::Node& n) { n["extrinsics"]["T_32"].remove(3); }, {"extrinsics.T_32", "4x4"}},
      {"no_coeffs", [](YAML::Node& n) { n["intrinsics"]["cam3"].remove("distortion_coeffs"); },
       {"intrinsics.cam3.distortion_coeffs"}},
      {"model", [](YAML::Node& n) { n["intrinsics"]["cam0"]["distortion_model"] = "fov"; },
       {"intrinsics.cam0.distortion_model", "fov"}},
      {"q", [](YAML::Node& n) { n["disparity_to_depth"]["cams_03"][3][2] = 1.5; }, {"disparity_to_depth.cams_03"}},
  };
  for (const Case& c : cases) {
    YAML::Node n = YAML::LoadFile(SharedData(kDsec));
    c.edit(n);
    const std::string path = dir / (c.name + ".yaml");
    WriteYaml(n, path);
    std::vector<std::string> expect = c.expect;
    expect.push_back(path);
    ExpectDataError([&] { LoadDsecCamToCam(path); }, expect);
  }
}

TEST(CalibrationErrors, KalibrMissingRectification) {
  TempDir dir;
  {
    YAML::Node n = YAML::LoadFile(SharedData(kCamchain));
    n["cam1"].remove("projection_matrix");
    WriteYaml(n, dir / "no_p.yaml");
    ExpectDataError([&] { LoadKalibrCamchain(dir / "no_p.yaml"); },
                    {"no_p.yaml", "cam1.projection_matrix", "no rectification"});
  }
  {
    YAML::Node n = YAML::LoadFile(SharedData(kCamchain));
    n["cam1"].remove("T_cn_cnm1");
    WriteYaml(n, dir / "no_t.yaml");
    ExpectDataError([&] { LoadKalibrCamchain(dir / "no_t.yaml"); }, {"no_t.yaml", "cam1.T_cn_cnm1"});
  }
  {
    YAML::Node n = YAML::LoadFile(SharedData(kCamchain));
    n["cam0"]["camera_model"] = "omni";
    WriteYaml(n, dir / "omni.yaml");
    ExpectDataError([&] { LoadKalibrCamchain(dir / "omni.yaml"); }, {"omni.yaml", "cam0.camera_model", "pinhole"});
  }
  {
    YAML::Node n = YAML::LoadFile(SharedData(kCamchain));
    n["cam0"]["intrinsics"].push_back(1.0);
    WriteYaml(n, dir / "k5.yaml");
    ExpectDataError([&] { LoadKalibrCamchain(dir / "k5.yaml"); }, {"k5.yaml", "cam0.intrinsics", "5"});
  }
}

TEST(CalibrationErrors, MvsecLutText) {
  TempDir dir;
  WriteFileAtomic(dir / "short_row.txt", "1 2 3\n4 5\n");
  ExpectDataError([&] { LoadMvsecLutText(dir / "short_row.txt", 3, 2); }, {"short_row.txt:2", "2 values"});
  WriteFileAtomic(dir / "rows.txt", "1 2 3\n");
  ExpectDataError([&] { LoadMvsecLutText(dir / "rows.txt", 3, 2); }, {"rows.txt", "1 rows"});
  WriteFileAtomic(dir / "bad.txt", "1 2 3\n4 x 6\n");
  ExpectDataError([&] { LoadMvsecLutText(dir / "bad.txt", 3, 2); }, {"bad.txt:2", "'x'"});
  WriteFileAtomic(dir / "ok.txt", "1 -2.5 3e-1\n4 5 6\n\n");
  const cv::Mat m = LoadMvsecLutText(dir / "ok.txt", 3, 2);
  EXPECT_EQ(m.at<double>(0, 1), -2.5);
  EXPECT_EQ(m.at<double>(0, 2), 0.3);
  EXPECT_EQ(m.at<double>(1, 0), 4.0);
  // The real LUT: left_x_map[0][0] = -106.6652 and [130][170] = 173.2785 (first printed values).
  const cv::Mat lx = LoadMvsecLutText(SharedData("calib/mvsec/indoor_flying_left_x_map.txt"), 346, 260);
  EXPECT_EQ(lx.at<double>(0, 0), -106.6652);
  EXPECT_EQ(lx.at<double>(130, 170), 173.2785);
  ExpectDataError([&] { LoadMvsecLutText(SharedData("calib/mvsec/indoor_flying_left_x_map.txt"), 345, 260); },
                  {"indoor_flying_left_x_map.txt:1", "more than 345 values"});
}

// ------------------------------------------------------------------------------------------------
// Writers
// ------------------------------------------------------------------------------------------------

// All key paths of a YAML tree (sequences count as leaves).
void KeyPaths(const YAML::Node& n, const std::string& prefix, std::set<std::string>* out) {
  if (!n.IsMap()) return;
  for (const auto& kv : n) {
    const std::string k = prefix.empty() ? kv.first.as<std::string>() : prefix + "." + kv.first.as<std::string>();
    out->insert(k);
    KeyPaths(kv.second, k, out);
  }
}
std::set<std::string> KeyPaths(const std::string& file) {
  std::set<std::string> s;
  KeyPaths(YAML::LoadFile(file), "", &s);
  return s;
}

TEST(CalibrationWriters, EsvoRoundTripAndLayout) {
  TempDir dir;
  for (const StereoRig& rig : {Rpg(), Mvsec()}) {
    WriteEsvoCalibration(rig, dir / "left.yaml", dir / "right.yaml");
    const StereoRig back = LoadEsvoCalibration(dir / "left.yaml", dir / "right.yaml");
    ExpectSameRig(rig, back, 1e-15, "esvo " + std::to_string(rig.left.width));
    EXPECT_EQ(back.right.model, rig.right.model);
  }
  // Same keys as ESVO's real files (camera_name included).
  EXPECT_EQ(KeyPaths(dir / "left.yaml"), KeyPaths(SharedData("calib/mvsec/left.yaml")));
  EXPECT_EQ(KeyPaths(dir / "right.yaml"), KeyPaths(SharedData("calib/mvsec/right.yaml")));
  // A DSEC rig in the ESVO layout (rectified size = raw size holds for DSEC).
  const StereoRig dsec = Dsec();
  WriteEsvoCalibration(dsec, dir / "l.yaml", dir / "r.yaml");
  ExpectSameRig(dsec, LoadEsvoCalibration(dir / "l.yaml", dir / "r.yaml"), 1e-15, "esvo dsec");
}

TEST(CalibrationWriters, DsecRoundTripAndLayout) {
  TempDir dir;
  const StereoRig rig = Dsec();
  WriteDsecCamToCam(rig, dir / "cam_to_cam.yaml");
  const StereoRig back = LoadDsecCamToCam(dir / "cam_to_cam.yaml");
  ExpectSameRig(rig, back, 1e-15, "dsec");
  EXPECT_EQ(back.Baseline(), rig.Baseline());
  // Written keys are a subset of the real file's, and cover everything the event pair needs.
  const std::set<std::string> written = KeyPaths(dir / "cam_to_cam.yaml");
  const std::set<std::string> real = KeyPaths(SharedData(kDsec));
  for (const std::string& k : written) EXPECT_TRUE(real.count(k)) << "extra key " << k;
  for (const std::string& k : real) {
    const bool event_pair = k.rfind("intrinsics.cam0", 0) == 0 || k.rfind("intrinsics.cam3", 0) == 0 ||
                            k.rfind("intrinsics.camRect0", 0) == 0 || k.rfind("intrinsics.camRect3", 0) == 0 ||
                            k == "extrinsics.T_10" || k == "extrinsics.T_21" || k == "extrinsics.T_32" ||
                            k == "extrinsics.R_rect0" || k == "extrinsics.R_rect3" || k == "disparity_to_depth.cams_03";
    if (event_pair) {
      EXPECT_TRUE(written.count(k)) << "missing key " << k;
    }
  }
  // The written Q is the real one (up to the -0.0 of Q[3][3]).
  const YAML::Node q_w = YAML::LoadFile(dir / "cam_to_cam.yaml")["disparity_to_depth"]["cams_03"];
  const YAML::Node q_r = YAML::LoadFile(SharedData(kDsec))["disparity_to_depth"]["cams_03"];
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(q_w[r][c].as<double>(), q_r[r][c].as<double>(), 1e-9) << r << c;
  }

  // Other rigs: the MVSEC rig is stored exactly; P_right(0,3) is re-derived from the extrinsics.
  const StereoRig mvsec = Mvsec();
  WriteDsecCamToCam(mvsec, dir / "mvsec.yaml");
  const StereoRig mvsec_back = LoadDsecCamToCam(dir / "mvsec.yaml");
  ExpectSameRig(mvsec, mvsec_back, 1e-15, "dsec mvsec");
  // The RPG file's P (6 digits) differs from -fx |R_rect_right t| by 3.6e-6 relative.
  const StereoRig rpg = Rpg();
  WriteDsecCamToCam(rpg, dir / "rpg.yaml");
  StereoRig rpg_back = LoadDsecCamToCam(dir / "rpg.yaml");
  const double b_t = (rpg.R_rect_right * rpg.T_right_left.translation()).norm();
  EXPECT_NEAR(rpg_back.P_right(0, 3), -rpg.fx() * b_t, 1e-12);
  EXPECT_NEAR(rpg_back.P_right(0, 3), rpg.P_right(0, 3), 1e-4);  // 8.3e-5 px
  rpg_back.P_right(0, 3) = rpg.P_right(0, 3);
  ExpectSameRig(rpg, rpg_back, 1e-15, "dsec rpg");
}

TEST(CalibrationWriters, KalibrRoundTripAndLayout) {
  TempDir dir;
  for (const StereoRig& rig : {LoadKalibrCamchain(SharedData(kCamchain)), Rpg(), Dsec()}) {
    WriteKalibrCamchain(rig, dir / "camchain.yaml");
    ExpectSameRig(rig, LoadKalibrCamchain(dir / "camchain.yaml"), 1e-15, "kalibr " + rig.source);
  }
  const std::set<std::string> written = KeyPaths(dir / "camchain.yaml");
  std::set<std::string> real = KeyPaths(SharedData(kCamchain));
  real.erase("T_cam0_lidar");
  real.erase("cam0.T_cam_imu");
  real.erase("cam1.T_cam_imu");
  EXPECT_EQ(written, real);
}

TEST(CalibrationWriters, NoneAndK3RoundTrip) {
  TempDir dir;
  StereoRig rig = Dsec();
  rig.left.dist[4] = 0.01;  // radtan k3 -> 5 coefficients
  rig.right.model = DistortionModel::kNone;
  rig.right.dist.fill(0.0);
  WriteKalibrCamchain(rig, dir / "camchain.yaml");
  ExpectSameRig(rig, LoadKalibrCamchain(dir / "camchain.yaml"), 1e-15, "kalibr none/k3");
  WriteDsecCamToCam(rig, dir / "cam_to_cam.yaml");
  ExpectSameRig(rig, LoadDsecCamToCam(dir / "cam_to_cam.yaml"), 1e-15, "dsec none/k3");
  // ESVO (ROS camera_info) has no "none": plumb_bob with zero coefficients.
  WriteEsvoCalibration(rig, dir / "left.yaml", dir / "right.yaml");
  StereoRig esvo = LoadEsvoCalibration(dir / "left.yaml", dir / "right.yaml");
  EXPECT_EQ(esvo.right.model, DistortionModel::kRadTan);
  esvo.right.model = DistortionModel::kNone;
  ExpectSameRig(rig, esvo, 1e-15, "esvo none/k3");
}

TEST(CalibrationWriters, RejectInvalidOrUnrepresentableRigs) {
  TempDir dir;
  StereoRig bad = Dsec();
  bad.P_right(0, 3) = -bad.P_right(0, 3);
  ExpectDataError([&] { WriteDsecCamToCam(bad, dir / "c.yaml"); }, {"c.yaml", "P(0,3)"});
  EXPECT_FALSE(FileExists(dir / "c.yaml"));
  StereoRig crop = Dsec();
  crop.rect_width = 600;
  ExpectDataError([&] { WriteEsvoCalibration(crop, dir / "l.yaml", dir / "r.yaml"); }, {"l.yaml", "rectified"});
  ExpectDataError([&] { WriteKalibrCamchain(crop, dir / "k.yaml"); }, {"k.yaml", "rectified"});
  // DSEC stores the rectified size separately, so a cropped rectified image is fine there.
  WriteDsecCamToCam(crop, dir / "crop.yaml");
  EXPECT_EQ(LoadDsecCamToCam(dir / "crop.yaml").rect_width, 600);
}

}  // namespace
}  // namespace the_sean
