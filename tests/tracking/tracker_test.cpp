#include "the_sean/tracking/tracker.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <limits>

#include "synthetic_scene.hpp"
#include "testing/test_utils.hpp"
#include "the_sean/util/config.hpp"
#include "the_sean/util/error.hpp"
#include "the_sean/util/rng.hpp"

namespace the_sean {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr int64_t kT = 10'000'000;  // any stamp; tracking does not use it

// One 10 ms step at 1 m/s and 90 deg/s.
constexpr double kStepRad = 0.9 * kDeg;
constexpr double kStepM = 0.010;

/// A reference map at the world origin, the last tracked pose three steps away from it, and the
/// true current pose one more step away (random axes and directions per seed).
struct Scenario {
  StereoRig rig;
  ReferenceMap map;
  SE3 T_world_last, T_world_true;
  TrackingMaps maps;
};

Scenario MakeScenario(uint64_t seed, double steps = 1.0) {
  Scenario s;
  s.rig = testing::MvsecLikeRig();
  s.map.t_ns = 0;
  s.map.T_world_ref = SE3::Identity();
  s.map.points_ref = testing::MakeEdgeScene(s.rig, seed);
  Rng rng(HashKeys(seed, 99));
  auto unit = [&]() { return Vec3(rng.Normal(), rng.Normal(), rng.Normal()).normalized(); };
  s.T_world_last = testing::MotionOffset(unit(), 3 * kStepRad, 3 * kStepM * unit());
  s.T_world_true = s.T_world_last * testing::MotionOffset(unit(), steps * kStepRad, steps * kStepM * unit());
  s.maps = testing::RenderNegativeTs(s.rig, s.map.points_ref, s.T_world_true.inverse() * s.map.T_world_ref);
  return s;
}

TrackingResult TrackOnce(const TrackingOptions& opt, const Scenario& s, const cv::Mat& mask = cv::Mat(),
                         uint64_t seed = 1) {
  Tracker tracker(opt, s.rig, mask, seed);
  tracker.SetReference(s.map);
  return tracker.Track(s.maps, kT, s.T_world_last);
}

// ---------------------------------------------------------------------------------------------
// Recovery of one inter-frame motion (0.9 deg + 10 mm) from the zero-motion guess. Required
// accuracy: 10 % of the step (0.09 deg, 1 mm), i.e. ~0.3 px at f = 200 px.

TEST(TrackerRecovery, FullLmRecoversOneStepWithEsvoIterationBudget) {
  TrackingOptions opt;
  opt.solver = TrackingSolver::kFullLm;  // max_iterations 10 (ESVO)
  for (uint64_t seed : {11, 12, 13, 14, 15}) {
    const Scenario s = MakeScenario(seed);
    const TrackingResult r = TrackOnce(opt, s);
    ASSERT_TRUE(r.ok) << seed;
    EXPECT_LE(r.iterations, opt.max_iterations);
    EXPECT_LT(testing::RotationErrorDeg(r.T_world_cur, s.T_world_true), 0.09) << seed;
    EXPECT_LT(testing::TranslationErrorM(r.T_world_cur, s.T_world_true), 0.001) << seed;
  }
}

// ESVO's mini-batch LM takes one trust-region step per iteration with a fresh radius
// ||diag(colnorm J) x|| <= 100, which on this TS moves the pose by ~0.06 deg / 2 mm per
// iteration: 10 iterations cannot absorb a 0.9 deg step (see the solver study), 40 can.
TEST(TrackerRecovery, EsvoMiniBatchRecoversOneStepGivenEnoughIterations) {
  TrackingOptions opt;
  opt.solver = TrackingSolver::kEsvoMiniBatch;
  opt.max_iterations = 40;
  int recovered = 0;
  for (uint64_t seed : {11, 12, 13, 14, 15}) {
    const Scenario s = MakeScenario(seed);
    const TrackingResult r = TrackOnce(opt, s);
    ASSERT_TRUE(r.ok) << seed;
    const double er = testing::RotationErrorDeg(r.T_world_cur, s.T_world_true);
    const double et = testing::TranslationErrorM(r.T_world_cur, s.T_world_true);
    EXPECT_LT(er, 0.3) << seed;
    EXPECT_LT(et, 0.0033) << seed;
    recovered += er < 0.09 && et < 0.001;
  }
  EXPECT_GE(recovered, 4);
}

// RMS image distance [px] between the map points projected with T_world_a and with T_world_b.
double ReprojectionRmsPx(const Scenario& s, const SE3& T_world_a, const SE3& T_world_b) {
  double sum = 0;
  int n = 0;
  for (const Vec3& p : s.map.points_ref) {
    const Vec3 a = T_world_a.inverse() * s.map.T_world_ref * p, b = T_world_b.inverse() * s.map.T_world_ref * p;
    const Vec2 ua = s.rig.fx() * a.head<2>() / a.z(), ub = s.rig.fx() * b.head<2>() / b.z();
    sum += (ua - ub).squaredNorm();
    ++n;
  }
  return std::sqrt(sum / n);
}

TEST(TrackerRecovery, EsvoMiniBatchTenIterationsReduceTheError) {
  TrackingOptions opt;  // ESVO defaults: esvo_minibatch, 10 iterations, batches of 300
  for (uint64_t seed : {11, 12, 13}) {
    const Scenario s = MakeScenario(seed);
    const TrackingResult r = TrackOnce(opt, s);
    ASSERT_TRUE(r.ok) << seed;
    EXPECT_EQ(r.iterations, 10) << seed;  // the xtol test never fires this far from convergence
    const double before = ReprojectionRmsPx(s, s.T_world_last, s.T_world_true);
    const double after = ReprojectionRmsPx(s, r.T_world_cur, s.T_world_true);
    EXPECT_LT(after, 0.5 * before) << seed;
  }
}

TEST(TrackerRecovery, StartingAtTheTruthStaysThere) {
  for (TrackingSolver solver : {TrackingSolver::kEsvoMiniBatch, TrackingSolver::kFullLm}) {
    TrackingOptions opt;
    opt.solver = solver;
    const Scenario s = MakeScenario(21);
    Tracker tracker(opt, s.rig, cv::Mat(), 1);
    tracker.SetReference(s.map);
    const TrackingResult r = tracker.Track(s.maps, kT, s.T_world_true);
    ASSERT_TRUE(r.ok);
    // Within the required accuracy (the cost minimum of the blurred, bilinearly sampled TS is
    // a few hundredths of a pixel off the truth).
    EXPECT_LT(testing::RotationErrorDeg(r.T_world_cur, s.T_world_true), 0.09);
    EXPECT_LT(testing::TranslationErrorM(r.T_world_cur, s.T_world_true), 0.001);
    EXPECT_EQ(r.num_valid, r.num_points);
  }
}

// ---------------------------------------------------------------------------------------------
// Post-solve information, recomputed independently of registration.cpp: projection with P,
// validity, bilinear sampling and J = g^T D R_cur_ref [2[p]x | -I] written out here.

struct Independent {
  Mat6 H = Mat6::Zero();
  double ssr = 0, ssr_valid = 0, sum_abs = 0;
  int num_valid = 0;
};

double Sample(const cv::Mat& m, double u, double v) {
  const int u0 = static_cast<int>(std::floor(u)), v0 = static_cast<int>(std::floor(v));
  const double a = u - u0, b = v - v0;
  return (1 - a) * (1 - b) * m.at<float>(v0, u0) + a * (1 - b) * m.at<float>(v0, u0 + 1) +
         (1 - a) * b * m.at<float>(v0 + 1, u0) + a * b * m.at<float>(v0 + 1, u0 + 1);
}

Independent Recompute(const StereoRig& rig, const std::vector<Vec3>& pts, const SE3& T_world_ref,
                      const SE3& T_world_cur, const TrackingMaps& maps, const cv::Mat& mask, int border) {
  Independent out;
  const SE3 T_cur_ref = T_world_cur.inverse() * T_world_ref;
  const Mat3 R = T_cur_ref.linear();
  const Mat34& P = rig.P_left;
  const int W = rig.rect_width, H = rig.rect_height;
  for (const Vec3& p : pts) {
    const Vec3 pc = T_cur_ref * p;
    const Vec3 x = P.leftCols<3>() * pc + P.col(3);
    bool valid = x.z() > 0;
    double u = 0, v = 0;
    if (valid) {
      u = x.x() / x.z();
      v = x.y() / x.z();
      valid = u >= border && v >= border && u < W - 1 - border && v < H - 1 - border;
    }
    if (valid && !mask.empty()) {
      const int iu = static_cast<int>(u), iv = static_cast<int>(v);
      valid = mask.at<uchar>(iv, iu) && mask.at<uchar>(iv, iu + 1) && mask.at<uchar>(iv + 1, iu) &&
              mask.at<uchar>(iv + 1, iu + 1);
    }
    if (!valid) {
      out.ssr += 255.0 * 255.0;
      continue;
    }
    const double r = Sample(maps.neg_ts, u, v);
    const Eigen::RowVector2d g(Sample(maps.grad_x, u, v), Sample(maps.grad_y, u, v));
    Eigen::Matrix<double, 2, 3> D;  // d(x/z, y/z)/d pc for P = [K | 0]
    D << P(0, 0) / pc.z(), P(0, 1) / pc.z(), (P(0, 2) - u) / pc.z(), P(1, 0) / pc.z(), P(1, 1) / pc.z(),
        (P(1, 2) - v) / pc.z();
    Eigen::Matrix<double, 3, 6> G;
    G.leftCols<3>() = 2.0 * Hat(p);
    G.rightCols<3>() = -Mat3::Identity();
    const Row6 J = g * D * R * G;
    out.H += J.transpose() * J;
    out.ssr += r * r;
    out.ssr_valid += r * r;
    out.sum_abs += std::abs(r);
    ++out.num_valid;
  }
  return out;
}

TEST(TrackerInformation, ITrackEqualsTraceOverSsrComputedIndependently) {
  Scenario s = MakeScenario(31);
  // Points that never project validly: behind the camera, far outside the image, in the mask.
  const std::size_t n_scene = s.map.points_ref.size();
  for (int i = 0; i < 150; ++i) {
    s.map.points_ref.push_back(Vec3(0.01 * i, 0.1, -1.0 - 0.01 * i));
    s.map.points_ref.push_back(Vec3(5.0 + 0.01 * i, 0.0, 1.0));
  }
  cv::Mat mask(s.rig.rect_height, s.rig.rect_width, CV_8U, cv::Scalar(255));
  mask(cv::Rect(0, 0, 40, s.rig.rect_height)).setTo(0);
  for (TrackingSolver solver : {TrackingSolver::kEsvoMiniBatch, TrackingSolver::kFullLm}) {
    TrackingOptions opt;
    opt.solver = solver;
    opt.max_registration_points = 100000;  // sample = the whole map, so the sums are comparable
    const TrackingResult r = TrackOnce(opt, s, mask);
    ASSERT_TRUE(r.ok);
    ASSERT_EQ(r.num_points, static_cast<int>(s.map.points_ref.size()));
    const Independent ind =
        Recompute(s.rig, s.map.points_ref, s.map.T_world_ref, r.T_world_cur, s.maps, mask, opt.border_px);
    EXPECT_EQ(r.num_valid, ind.num_valid);
    EXPECT_LE(r.num_valid, static_cast<int>(n_scene));
    EXPECT_NEAR(r.ssr, ind.ssr, 1e-9 * ind.ssr);
    EXPECT_NEAR(r.ssr_valid, ind.ssr_valid, 1e-9 * ind.ssr_valid);
    // Every invalid point counts as r = 255 among the M measurements.
    EXPECT_NEAR(r.ssr - r.ssr_valid, 255.0 * 255.0 * (r.num_points - r.num_valid), 1e-6 * r.ssr);
    EXPECT_NEAR(r.trace_JtJ, ind.H.trace(), 1e-9 * ind.H.trace());
    EXPECT_NEAR(r.trace_rot, (ind.H.topLeftCorner<3, 3>().trace()), 1e-9 * ind.H.trace());
    EXPECT_NEAR(r.trace_trans, (ind.H.bottomRightCorner<3, 3>().trace()), 1e-9 * ind.H.trace());
    EXPECT_NEAR(r.trace_rot + r.trace_trans, r.trace_JtJ, 1e-12 * r.trace_JtJ);
    EXPECT_THAT(r.JtJ, testing::EigenNear(ind.H, 1e-9 * ind.H.norm()));
    const double min_eig = Eigen::SelfAdjointEigenSolver<Mat6>(ind.H).eigenvalues().minCoeff();
    EXPECT_NEAR(r.min_eigenvalue, min_eig, 1e-6 * std::abs(min_eig) + 1e-9 * ind.H.norm());
    EXPECT_GT(r.min_eigenvalue, 0.0);
    EXPECT_DOUBLE_EQ(r.i_track, r.trace_JtJ / r.ssr);
    EXPECT_NEAR(r.i_track, ind.H.trace() / ind.ssr, 1e-9 * r.i_track);
    EXPECT_NEAR(r.mean_residual, ind.sum_abs / ind.num_valid, 1e-9 * r.mean_residual);
  }
}

TEST(TrackerInformation, InvalidPointsDoNotDisturbTheSolve) {
  const Scenario clean = MakeScenario(41);
  Scenario junk = clean;
  // 30 % junk points that can never be observed.
  const std::size_t n = clean.map.points_ref.size();
  for (std::size_t i = 0; i < 3 * n / 10; ++i)
    junk.map.points_ref.push_back(i % 2 ? Vec3(0.1, 0.2, -2.0) : Vec3(10.0 + 1e-4 * i, 0.0, 1.0));
  TrackingOptions opt;
  opt.solver = TrackingSolver::kFullLm;
  opt.max_registration_points = 100000;
  const TrackingResult a = TrackOnce(opt, clean);
  const TrackingResult b = TrackOnce(opt, junk);
  ASSERT_TRUE(a.ok);
  ASSERT_TRUE(b.ok);
  EXPECT_EQ(b.num_points, static_cast<int>(junk.map.points_ref.size()));
  EXPECT_EQ(b.num_valid, a.num_valid);
  EXPECT_LT(testing::RotationErrorDeg(b.T_world_cur, junk.T_world_true), 0.09);
  EXPECT_LT(testing::TranslationErrorM(b.T_world_cur, junk.T_world_true), 0.001);
  // Same information, more squared residual: I_track drops with the fraction of lost points.
  EXPECT_NEAR(b.trace_JtJ, a.trace_JtJ, 1e-6 * a.trace_JtJ);
  EXPECT_LT(b.i_track, a.i_track);
}

// ---------------------------------------------------------------------------------------------
// Tracking loss.

TEST(TrackerLoss, TooFewReferencePoints) {
  Scenario s = MakeScenario(51);
  s.map.points_ref.resize(299);  // below min_points = 300 (ESVO: BATCH_SIZE)
  for (TrackingSolver solver : {TrackingSolver::kEsvoMiniBatch, TrackingSolver::kFullLm}) {
    TrackingOptions opt;
    opt.solver = solver;
    const TrackingResult r = TrackOnce(opt, s);
    EXPECT_FALSE(r.ok);
    EXPECT_EQ(r.num_points, 299);
    EXPECT_EQ(r.iterations, 0);
  }
  s.map.points_ref.resize(300);
  EXPECT_TRUE(TrackOnce(TrackingOptions(), s).ok);
}

TEST(TrackerLoss, EmptyMap) {
  Scenario s = MakeScenario(52);
  s.map.points_ref.clear();
  const TrackingResult r = TrackOnce(TrackingOptions(), s);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.num_points, 0);
  EXPECT_EQ(r.num_valid, 0);
}

TEST(TrackerLoss, TooFewValidProjections) {
  Scenario s = MakeScenario(53);
  // Turn the camera by 90 deg (the horizontal field of view is +-41 deg): no point stays in view.
  const SE3 far_away = s.T_world_last * testing::MotionOffset(Vec3(0, 1, 0), 90 * kDeg, Vec3::Zero());
  for (TrackingSolver solver : {TrackingSolver::kEsvoMiniBatch, TrackingSolver::kFullLm}) {
    TrackingOptions opt;
    opt.solver = solver;
    Tracker tracker(opt, s.rig, cv::Mat(), 1);
    tracker.SetReference(s.map);
    const TrackingResult r = tracker.Track(s.maps, kT, far_away);
    EXPECT_FALSE(r.ok);
    EXPECT_LT(r.num_valid, opt.min_valid_fraction * r.num_points);
  }
}

TEST(TrackerLoss, NonFiniteInputs) {
  const Scenario s = MakeScenario(54);
  Tracker tracker(TrackingOptions(), s.rig, cv::Mat(), 1);
  tracker.SetReference(s.map);
  SE3 nan_pose = s.T_world_last;
  nan_pose.translation().x() = std::numeric_limits<double>::quiet_NaN();
  const TrackingResult a = tracker.Track(s.maps, kT, nan_pose);
  EXPECT_FALSE(a.ok);
  TrackingMaps bad = s.maps;
  bad.neg_ts = s.maps.neg_ts.clone();
  bad.neg_ts.setTo(std::numeric_limits<float>::quiet_NaN());
  for (TrackingSolver solver : {TrackingSolver::kEsvoMiniBatch, TrackingSolver::kFullLm}) {
    TrackingOptions opt;
    opt.solver = solver;
    Tracker t2(opt, s.rig, cv::Mat(), 1);
    t2.SetReference(s.map);
    const TrackingResult b = t2.Track(bad, kT, s.T_world_last);
    EXPECT_FALSE(b.ok);
    EXPECT_TRUE(b.T_world_cur.matrix().allFinite());
  }
}

TEST(TrackerLoss, ContractViolationsThrow) {
  const Scenario s = MakeScenario(55);
  Tracker tracker(TrackingOptions(), s.rig, cv::Mat(), 1);
  EXPECT_THROW(tracker.Track(s.maps, kT, s.T_world_last), InternalError);
  tracker.SetReference(s.map);
  TrackingMaps small;
  cv::resize(s.maps.neg_ts, small.neg_ts, cv::Size(100, 80));
  small.grad_x = small.neg_ts.clone();
  small.grad_y = small.neg_ts.clone();
  EXPECT_THROW(tracker.Track(small, kT, s.T_world_last), DataError);
  TrackingOptions bad;
  bad.min_points = 5;
  EXPECT_THROW(Tracker(bad, s.rig, cv::Mat(), 1), ConfigError);
}

// ---------------------------------------------------------------------------------------------
// Determinism and sampling.

void ExpectIdentical(const TrackingResult& a, const TrackingResult& b) {
  EXPECT_EQ(a.T_world_cur.matrix(), b.T_world_cur.matrix());
  EXPECT_EQ(a.JtJ, b.JtJ);
  EXPECT_EQ(a.ssr, b.ssr);
  EXPECT_EQ(a.i_track, b.i_track);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.evaluations, b.evaluations);
  EXPECT_EQ(a.num_valid, b.num_valid);
}

TEST(TrackerDeterminism, SameSeedSameResults) {
  const Scenario s = MakeScenario(61);
  const Scenario s2 = MakeScenario(62);
  for (TrackingSolver solver : {TrackingSolver::kEsvoMiniBatch, TrackingSolver::kFullLm}) {
    TrackingOptions opt;
    opt.solver = solver;
    Tracker a(opt, s.rig, cv::Mat(), 7), b(opt, s.rig, cv::Mat(), 7), c(opt, s.rig, cv::Mat(), 8);
    std::vector<TrackingResult> ra, rb, rc;
    // A sequence of calls and references: the sample stream depends on (seed, reference, call).
    for (const Scenario* sc : {&s, &s2}) {
      a.SetReference(sc->map);
      b.SetReference(sc->map);
      c.SetReference(sc->map);
      for (int k = 0; k < 2; ++k) {
        ra.push_back(a.Track(sc->maps, kT, sc->T_world_last));
        rb.push_back(b.Track(sc->maps, kT, sc->T_world_last));
        rc.push_back(c.Track(sc->maps, kT, sc->T_world_last));
      }
    }
    for (std::size_t i = 0; i < ra.size(); ++i) ExpectIdentical(ra[i], rb[i]);
    // ESVO re-samples on every call: same input, different 2000 of the ~10k points.
    EXPECT_NE(ra[0].ssr, ra[1].ssr);
    // Another seed draws other points.
    EXPECT_NE(ra[0].ssr, rc[0].ssr);
  }
}

TEST(TrackerDeterminism, OneSamplePerReferenceWithoutResampling) {
  const Scenario s = MakeScenario(63);
  TrackingOptions opt;
  opt.resample_each_call = false;
  Tracker a(opt, s.rig, cv::Mat(), 7);
  a.SetReference(s.map);
  const TrackingResult r1 = a.Track(s.maps, kT, s.T_world_last);
  const TrackingResult r2 = a.Track(s.maps, kT, s.T_world_last);
  ExpectIdentical(r1, r2);
  EXPECT_EQ(r1.num_points, opt.max_registration_points);
}

// ---------------------------------------------------------------------------------------------
// Initial guess.

TEST(PredictInitialPose, ZeroMotionAndConstantVelocity) {
  Vec6 xi;
  xi << 0.8, -0.2, 0.1, 0.3, 1.2, -0.5;  // twist per second (v [m/s], w [rad/s])
  const SE3 T0 = testing::MotionOffset(Vec3(1, 2, 3), 0.4, Vec3(1, -1, 0.5));
  auto pose_at = [&](double t_s) { return T0 * ExpSE3(t_s * xi); };
  const int64_t t1 = 1'000'000'000, t2 = 1'010'000'000, t3 = 1'030'000'000;
  const SE3 p1 = pose_at(1.0), p2 = pose_at(1.01), p3 = pose_at(1.03);
  const SE3 zero = PredictInitialPose(MotionPrior::kZero, p1, t1, p2, t2, t3);
  EXPECT_EQ(zero.matrix(), p2.matrix());
  const SE3 cv = PredictInitialPose(MotionPrior::kConstantVelocity, p1, t1, p2, t2, t3);
  EXPECT_THAT(cv.matrix(), testing::EigenNear(p3.matrix(), 1e-9));
  // No previous pose: zero motion.
  const SE3 none = PredictInitialPose(MotionPrior::kConstantVelocity, p2, t2, p2, t2, t3);
  EXPECT_EQ(none.matrix(), p2.matrix());
  // Capped at 10 ms: a 20 ms gap extrapolates 10 ms of motion; a cap beyond the gap changes nothing.
  const SE3 capped = PredictInitialPose(MotionPrior::kConstantVelocity, p1, t1, p2, t2, t3, 10'000'000);
  EXPECT_THAT(capped.matrix(), testing::EigenNear(pose_at(1.02).matrix(), 1e-9));
  const SE3 loose = PredictInitialPose(MotionPrior::kConstantVelocity, p1, t1, p2, t2, t3, 20'000'000);
  EXPECT_EQ(loose.matrix(), cv.matrix());
}

TEST(TrackingOptions, LoadsSolverNamesStrictly) {
  TrackingOptions opt;
  LoadOptions(YAML::Load("solver: full_lm\nmax_iterations: 20\nsecond_order: false\n"), &opt, "tracking");
  EXPECT_EQ(opt.solver, TrackingSolver::kFullLm);
  EXPECT_EQ(opt.max_iterations, 20);
  EXPECT_FALSE(opt.second_order);
  EXPECT_NO_THROW(CheckOptions(opt, "tracking"));
  EXPECT_THROW(LoadOptions(YAML::Load("solver: gauss\n"), &opt, "tracking"), ConfigError);
  EXPECT_THROW(LoadOptions(YAML::Load("max_points: 3\n"), &opt, "tracking"), ConfigError);
  LoadOptions(YAML::Load("batch_size: 3\n"), &opt, "tracking");
  EXPECT_THROW(CheckOptions(opt, "tracking"), ConfigError);
}

}  // namespace
}  // namespace the_sean
