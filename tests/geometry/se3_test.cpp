#include "the_sean/geometry/se3.hpp"

#include <gtest/gtest.h>

#include "testing/test_utils.hpp"

namespace the_sean {
namespace {

TEST(SE3, ExpLogRoundTrip) {
  for (const Vec6& xi : {Vec6((Vec6() << 0.1, -0.2, 0.3, 0.4, -0.5, 0.6).finished()),
                         Vec6((Vec6() << 1, 2, 3, 1e-9, 0, 0).finished()),
                         Vec6((Vec6() << 0, 0, 0, 0, 3.0, 0).finished())}) {
    EXPECT_THAT(LogSE3(ExpSE3(xi)), testing::EigenNear(xi, 1e-9));
  }
}

TEST(SE3, CayleyMatchesDefinitionAndInverts) {
  const Vec3 c(0.1, -0.05, 0.2);
  const Mat3 R = CayleyToRotation(c);
  EXPECT_NEAR((R * R.transpose() - Mat3::Identity()).norm(), 0.0, 1e-12);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
  EXPECT_THAT(RotationToCayley(R), testing::EigenNear(c, 1e-12));
  // Small c: R ~ I + 2 [c]x.
  const Vec3 s(1e-6, 2e-6, -1e-6);
  EXPECT_THAT(CayleyToRotation(s), testing::EigenNear(Mat3(Mat3::Identity() + 2.0 * Hat(s)), 1e-10));
}

TEST(SE3, OrthonormalizeProjectsOntoSO3) {
  Mat3 R = ExpSO3(Vec3(0.3, 0.2, -0.1));
  R(0, 0) += 1e-3;
  const Mat3 Q = OrthonormalizeRotation(R);
  EXPECT_NEAR((Q * Q.transpose() - Mat3::Identity()).norm(), 0.0, 1e-12);
  EXPECT_NEAR(Q.determinant(), 1.0, 1e-12);
}

}  // namespace
}  // namespace the_sean
