#include "the_sean/geometry/trajectory.hpp"

#include <gtest/gtest.h>

#include "testing/test_utils.hpp"
#include "the_sean/util/error.hpp"
#include "the_sean/util/fs.hpp"

namespace the_sean {
namespace {

TEST(Tum, ReadsRealFileDigitExact) {
  const Trajectory t = ReadTum(testing::SharedData("trajectories/rpg/box.txt"));
  EXPECT_EQ(t.size(), 3000u);
  EXPECT_EQ(t.stamp_ns(0), 1518196269772422000LL);
  EXPECT_NEAR(t.pose(0).translation().x(), 1.105146, 1e-12);
  const Eigen::Quaterniond q(t.pose(0).linear());
  EXPECT_NEAR(std::abs(q.w()), 0.347374 / Eigen::Vector4d(-0.452224, 0.637465, -0.518134, 0.347374).norm(), 1e-9);
}

TEST(Tum, WriteReadRoundTripAndEvoLayout) {
  testing::TempDir dir;
  Trajectory t;
  t.Push(1504645177500200033LL, MakeSE3(Eigen::Quaterniond(0.9, 0.1, -0.2, 0.3), Vec3(1.0, -2.0, 3.5)));
  t.Push(1504645177509701490LL, MakeSE3(Eigen::Quaterniond::Identity(), Vec3(0.0, 0.0, 0.0)));
  WriteTum(dir / "a.txt", t);
  const std::string text = ReadFile(dir / "a.txt");
  // One space between fields, no trailing space, 9-decimal stamp.
  EXPECT_EQ(text.find("  "), std::string::npos);
  EXPECT_EQ(text.find(" \n"), std::string::npos);
  EXPECT_EQ(text.substr(0, 21), "1504645177.500200033 ");
  const Trajectory back = ReadTum(dir / "a.txt");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back.stamp_ns(0), t.stamp_ns(0));
  EXPECT_LT((back.pose(0).matrix() - t.pose(0).matrix()).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(Tum, RejectsBadInputWithLineNumbers) {
  auto err = [](const std::string& text) {
    try {
      ParseTum(text, "f.txt");
    } catch (const DataError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(err("0 1 2 3 0 0 0\n").find("f.txt:1: expected 8 fields"), std::string::npos);
  EXPECT_NE(err("# c\n0 1 2 3 0 0 0 1\n1 1 2 x 0 0 0 1\n").find("f.txt:3: field 4 'x'"), std::string::npos);
  EXPECT_NE(err("").find("no poses"), std::string::npos);
  EXPECT_NE(err("1 0 0 0 0 0 0 1\n1 0 0 0 0 0 0 1\n").find("does not increase"), std::string::npos);
  EXPECT_NE(err("1 0 0 0 0 0 0 0\n").find("zero quaternion"), std::string::npos);
  EXPECT_NE(err("1 0 0 nan 0 0 0 1\n").find("finite"), std::string::npos);
}

TEST(Trajectory, InterpolatesLinearAndSlerp) {
  Trajectory t;
  t.Push(0, MakeSE3(Eigen::Quaterniond::Identity(), Vec3(0, 0, 0)));
  t.Push(1000, MakeSE3(Eigen::Quaterniond(Eigen::AngleAxisd(1.0, Vec3::UnitZ())), Vec3(2, 0, 0)));
  SE3 T;
  ASSERT_TRUE(t.Interpolate(250, &T));
  EXPECT_NEAR(T.translation().x(), 0.5, 1e-12);
  EXPECT_NEAR(Eigen::AngleAxisd(T.linear()).angle(), 0.25, 1e-12);
  EXPECT_FALSE(t.Interpolate(-1, &T));
  EXPECT_FALSE(t.Interpolate(1001, &T));
  ASSERT_TRUE(t.Interpolate(1000, &T));
  EXPECT_NEAR(T.translation().x(), 2.0, 1e-12);
}

}  // namespace
}  // namespace the_sean
