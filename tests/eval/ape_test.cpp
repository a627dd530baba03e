#include "the_sean/eval/ape.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "testing/test_utils.hpp"
#include "the_sean/util/error.hpp"

namespace the_sean {
namespace {

// Reproduces every statistic of ../shared/data/ape_golden/*/evo_ape.json (evo_ape, translation
// part, t_max_diff 0.01 s) for the four alignments.
class ApeGolden : public ::testing::TestWithParam<std::string> {};

TEST_P(ApeGolden, MatchesEvo) {
  const std::string dir = testing::SharedData("ape_golden/" + GetParam());
  const Trajectory ref = ReadTum(dir + "/groundtruth.txt");
  const Trajectory est = ReadTum(dir + "/estimate.txt");
  const YAML::Node golden = YAML::LoadFile(dir + "/evo_ape.json");  // JSON is YAML
  for (const auto& [name, alignment] : std::vector<std::pair<std::string, ApeAlignment>>{
           {"none", ApeAlignment::kNone}, {"se3", ApeAlignment::kSe3},
           {"sim3", ApeAlignment::kSim3}, {"origin", ApeAlignment::kOrigin}}) {
    SCOPED_TRACE(name);
    ApeOptions o;
    o.alignment = alignment;
    o.t_max_diff_s = golden["t_max_diff_s"].as<double>();
    const ApeResult r = ComputeApe(ref, est, o);
    const YAML::Node g = golden[name];
    EXPECT_EQ(r.pairs, static_cast<int>(g["pairs"].as<double>()));
    EXPECT_NEAR(r.rmse, g["rmse"].as<double>(), 1e-6);
    EXPECT_NEAR(r.mean, g["mean"].as<double>(), 1e-6);
    EXPECT_NEAR(r.median, g["median"].as<double>(), 1e-6);
    EXPECT_NEAR(r.std, g["std"].as<double>(), 1e-6);
    EXPECT_NEAR(r.min, g["min"].as<double>(), 1e-6);
    EXPECT_NEAR(r.max, g["max"].as<double>(), 1e-6);
    EXPECT_NEAR(r.sse, g["sse"].as<double>(), 1e-6 * std::max(1.0, g["sse"].as<double>()));
  }
}

INSTANTIATE_TEST_SUITE_P(Pairs, ApeGolden, ::testing::Values("rpg_bin", "dsec_zc04a"));

TEST(Ape, IdenticalTrajectoriesGiveZero) {
  const Trajectory t = ReadTum(testing::SharedData("trajectories/rpg/desk.txt"));
  for (ApeAlignment a : {ApeAlignment::kNone, ApeAlignment::kSe3, ApeAlignment::kSim3, ApeAlignment::kOrigin}) {
    ApeOptions o;
    o.alignment = a;
    const ApeResult r = ComputeApe(t, t, o);
    EXPECT_EQ(r.pairs, static_cast<int>(t.size()));
    EXPECT_LT(r.rmse, 1e-9);
  }
}

TEST(Ape, RigidlyMovedEstimateAlignsToZero) {
  const Trajectory t = ReadTum(testing::SharedData("trajectories/rpg/desk.txt"));
  const SE3 T = MakeSE3(Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized())), Vec3(3, -1, 2));
  const Trajectory moved = t.LeftMultiplied(T);
  ApeOptions o;
  o.alignment = ApeAlignment::kSe3;
  EXPECT_LT(ComputeApe(t, moved, o).rmse, 1e-9);
  o.alignment = ApeAlignment::kNone;
  EXPECT_GT(ComputeApe(t, moved, o).rmse, 0.5);
}

TEST(Ape, NoPairsIsADataError) {
  Trajectory a, b;
  a.Push(0, SE3::Identity());
  a.Push(1000000000, SE3::Identity());
  b.Push(5000000000, SE3::Identity());
  EXPECT_THROW(ComputeApe(a, b, ApeOptions{}), DataError);
}

}  // namespace
}  // namespace the_sean
