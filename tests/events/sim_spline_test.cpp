#include "the_sean/events/sim/spline.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "testing/test_utils.hpp"
#include "the_sean/util/error.hpp"
#include "the_sean/util/rng.hpp"
#include "the_sean/util/time.hpp"

namespace the_sean {
namespace {

// Irregularly spaced knots of a wiggly 6-DoF motion with a quaternion sign flip in the input.
Trajectory WigglyKnots() {
  Trajectory k;
  Rng rng(7);
  int64_t t = 1000 * kNsPerSec;
  for (int i = 0; i < 40; ++i) {
    const double s = i * 0.05;
    const Vec3 p(std::sin(3 * s) + 0.01 * rng.Normal(), 0.5 * std::cos(2 * s), 0.2 * s * s);
    Eigen::Quaterniond q(Eigen::AngleAxisd(0.7 * std::sin(2 * s), Vec3(0.3, 1.0, -0.2).normalized()));
    if (i % 3 == 1) q.coeffs() = -q.coeffs();  // same rotation, opposite sign
    k.Push(t, MakeSE3(q, p));
    t += static_cast<int64_t>((0.04 + 0.02 * rng.Uniform()) * 1e9);
  }
  return k;
}

TEST(Se3Spline, PassesExactlyThroughEveryKnot) {
  const Trajectory k = WigglyKnots();
  const Se3Spline s(k);
  for (std::size_t i = 0; i < k.size(); ++i) {
    const SE3 T = s.Pose(k.stamp_ns(i));
    EXPECT_EQ(T.translation(), k.pose(i).translation()) << "knot " << i;  // bit-exact
    EXPECT_LT((T.linear() - k.pose(i).linear()).cwiseAbs().maxCoeff(), 1e-14) << "knot " << i;
  }
}

TEST(Se3Spline, ReproducesRealGroundTruthAtItsStamps) {
  const Trajectory k = ReadTum(testing::SharedData("trajectories/mvsec/indoor_flying1.txt"));
  const Se3Spline s(k);
  double worst = 0.0;
  for (std::size_t i = 0; i < k.size(); i += 7) {
    worst = std::max(worst, (s.Pose(k.stamp_ns(i)).matrix() - k.pose(i).matrix()).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-14);
}

TEST(Se3Spline, IsC2AcrossKnots) {
  const Trajectory k = WigglyKnots();
  const Se3Spline s(k);
  // Value, first and second derivative are continuous at interior knots: compare the limits from
  // the left and the right (1 ns away), and check the derivatives against finite differences.
  for (std::size_t i = 1; i + 1 < k.size(); ++i) {
    const int64_t t = k.stamp_ns(i);
    std::array<double, 7> vl, dl, al, vr, dr, ar;
    s.Components(t - 1, &vl, &dl, &al);
    s.Components(t + 1, &vr, &dr, &ar);
    for (int c = 0; c < 7; ++c) {
      EXPECT_NEAR(vl[c], vr[c], 1e-7) << "value, knot " << i << " comp " << c;
      EXPECT_NEAR(dl[c], dr[c], 1e-6) << "velocity, knot " << i << " comp " << c;
      EXPECT_NEAR(al[c], ar[c], 1e-4) << "acceleration, knot " << i << " comp " << c;
    }
  }
  // Analytic derivatives vs central differences inside a segment.
  const int64_t t = (k.stamp_ns(10) + k.stamp_ns(11)) / 2;
  const int64_t h = 100000;  // 0.1 ms
  std::array<double, 7> v0, d0, a0, vp, dp, ap, vm, dm, am;
  s.Components(t, &v0, &d0, &a0);
  s.Components(t + h, &vp, &dp, &ap);
  s.Components(t - h, &vm, &dm, &am);
  for (int c = 0; c < 7; ++c) {
    EXPECT_NEAR((vp[c] - vm[c]) / (2e-9 * h), d0[c], 1e-5 * (1 + std::abs(d0[c])));
    EXPECT_NEAR((dp[c] - dm[c]) / (2e-9 * h), a0[c], 1e-4 * (1 + std::abs(a0[c])));
  }
  // Natural end conditions: zero second derivative at both ends.
  s.Components(k.t_begin_ns(), &v0, &d0, &a0);
  for (int c = 0; c < 7; ++c) EXPECT_NEAR(a0[c], 0.0, 1e-9);
}

TEST(Se3Spline, TwistMatchesPoseFiniteDifferences) {
  const Se3Spline s(WigglyKnots());
  const int64_t t = s.t_begin_ns() + 700 * kNsPerMs + 123;
  const int64_t h = 20000;  // 20 us
  const SplineState st = s.Evaluate(t);
  const SE3 Tp = s.Pose(t + h), Tm = s.Pose(t - h);
  const Vec3 v_fd = (Tp.translation() - Tm.translation()) / (2e-9 * h);
  const Vec3 w_fd = LogSO3(Tm.linear().transpose() * Tp.linear()) / (2e-9 * h);
  EXPECT_LT((st.v_world - v_fd).norm(), 1e-5);
  EXPECT_LT((st.v_body - st.T_world_body.linear().transpose() * v_fd).norm(), 1e-5);
  EXPECT_LT((st.w_body - w_fd).norm(), 1e-4);
}

TEST(Se3Spline, RejectsOutOfRangeAndTooFewKnots) {
  const Se3Spline s(WigglyKnots());
  EXPECT_THROW(s.Pose(s.t_begin_ns() - 1), DataError);
  EXPECT_THROW(s.Pose(s.t_end_ns() + 1), DataError);
  Trajectory one;
  one.Push(0, SE3::Identity());
  EXPECT_THROW(Se3Spline{one}, DataError);
}

}  // namespace
}  // namespace the_sean
