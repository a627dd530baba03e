#include "the_sean/mapping/mapper.hpp"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "mapping/mapping_fixtures.hpp"
#include "representation/identity_maps.hpp"
#include "the_sean/util/rng.hpp"

namespace the_sean {
namespace {

constexpr int kW = 160, kH = 90;
constexpr double kF = 120.0, kB = 0.1, kZ = 1.2;  // disparity f b / Z = 10 px

/// A fronto-parallel textured plane seen by a static ideal rig, with events at random pixels.
struct PlaneScene {
  StereoRig rig = testing::IdealRig(kW, kH, kF, kB);
  RectificationMaps maps = testing::IdentityMaps(kW, kH);
  TimeSurfaceFrame ts;
  AdaptiveAccumulationFrame aa;
  EventArray events;

  PlaneScene() {
    ts.ts_left = testing::RenderShifted(kW, kH, 0.0);
    ts.ts_right = testing::RenderShifted(kW, kH, kF * kB / kZ);
    ts.ts_left.convertTo(ts.tracking.neg_ts, CV_32F, -1.0, 255.0);
    cv::Sobel(ts.tracking.neg_ts, ts.tracking.grad_x, CV_32F, 1, 0, 3, 1.0 / 8.0);
    cv::Sobel(ts.tracking.neg_ts, ts.tracking.grad_y, CV_32F, 0, 1, 3, 1.0 / 8.0);
    aa.count_raw = cv::Mat::zeros(kH, kW, CV_8U);
    aa.binary_rect = cv::Mat::zeros(kH, kW, CV_8U);
    Rng rng(11);
    const int n = 200000;  // 2000 events per 10 ms
    for (int i = 0; i < n; ++i) {
      const auto x = static_cast<uint16_t>(4 + rng.UniformInt(kW - 8));
      const auto y = static_cast<uint16_t>(4 + rng.UniformInt(kH - 8));
      const int64_t t = 1'000'000'000 + static_cast<int64_t>(i) * 1'000'000'000 / n;  // 1 s of events
      events.push_back(x, y, t, 1);
      events.xr.push_back(static_cast<float>(x));
      events.yr.push_back(static_cast<float>(y));
      if (t > 1'990'000'000) {
        uint8_t& c = aa.count_raw.at<uint8_t>(y, x);
        c = static_cast<uint8_t>(std::min(255, c + 1));
        aa.binary_rect.at<uint8_t>(y, x) = 255;
      }
    }
  }

  MappingInput Input(int64_t t_ns) const {
    MappingInput in;
    in.t_ns = t_ns;
    in.ts = &ts;
    in.aa = &aa;
    in.left_events = &events;
    in.T_world_obs = SE3::Identity();
    in.pose_at = [](int64_t, SE3* T) {
      *T = SE3::Identity();
      return true;
    };
    return in;
  }
};

MappingOptions Options(MappingMethod method) {
  MappingOptions o;
  o.method = method;
  o.denoising = false;
  o.sgm.min_points = 100;
  // The analytic texture has weaker gradients than real edges; the variance bound only gates
  // which points enter fusion here.
  o.stdvar_vis_threshold = 0.1;
  if (method == MappingMethod::kEsvo2) {
    o.aa_cells_x = 4;
    o.aa_cells_y = 3;
    o.aa_process_event_num = 1000;
    o.bm_zncc_threshold = 0.1;
  }
  return o;
}

struct RunOutput {
  std::vector<MappingResult> results;
  ReferenceMap ref;
};

RunOutput RunMapper(const PlaneScene& s, const MappingOptions& o, int threads, int steps) {
  ThreadPool pool(threads);
  StageTimer timer;
  std::unique_ptr<Mapper> m = Mapper::Create(o, s.rig, s.maps, s.maps, &pool, &timer);
  EXPECT_EQ(m->reference(), nullptr);
  RunOutput out;
  out.results.push_back(m->Initialize(s.Input(2'000'000'000)));
  EXPECT_TRUE(out.results.back().success);
  for (int k = 1; k <= steps; ++k) out.results.push_back(m->Step(s.Input(2'000'000'000)));
  EXPECT_NE(m->reference(), nullptr);
  if (m->reference() != nullptr) out.ref = *m->reference();
  for (const char* stage : {"sgm_init", "event_selection", "block_matching", "depth_refinement", "fusion"}) {
    EXPECT_GT(timer.TotalMs(stage), 0.0) << stage;
  }
  return out;
}

double MedianRelError(const ReferenceMap& ref) {
  std::vector<double> e;
  for (const Vec3& p : ref.points_ref) e.push_back(std::abs(p.z() - kZ) / kZ);
  std::sort(e.begin(), e.end());
  return e.empty() ? 1.0 : e[e.size() / 2];
}

class MapperTest : public ::testing::TestWithParam<MappingMethod> {};

TEST_P(MapperTest, RecoversPlaneDepth) {
  PlaneScene s;
  const RunOutput out = RunMapper(s, Options(GetParam()), 1, 3);
  const MappingResult& init = out.results.front();
  EXPECT_GE(init.n_sgm, 100);
  EXPECT_TRUE(init.published);
  for (std::size_t k = 1; k < out.results.size(); ++k) {
    const MappingResult& r = out.results[k];
    EXPECT_TRUE(r.success);
    EXPECT_GT(r.n_events, 0);
    EXPECT_GT(r.n_bm_matches, r.n_events / 2);
    EXPECT_GT(r.n_bm_valid, r.n_bm_matches / 2);
    EXPECT_LE(r.n_bm_valid, r.n_bm_matches);
    EXPECT_GT(r.map_size, 0);
  }
  EXPECT_GT(out.results.back().n_fused, 0);
  ASSERT_GT(out.ref.points_ref.size(), 500u);
  EXPECT_EQ(out.ref.points_ref.size(), out.ref.inv_depth_variance.size());
  EXPECT_LT(MedianRelError(out.ref), 0.01);
}

TEST_P(MapperTest, SameBitsForOneAndTwoThreads) {
  PlaneScene s;
  const RunOutput a = RunMapper(s, Options(GetParam()), 1, 3);
  const RunOutput b = RunMapper(s, Options(GetParam()), 2, 3);
  ASSERT_EQ(a.results.size(), b.results.size());
  for (std::size_t k = 0; k < a.results.size(); ++k) {
    EXPECT_EQ(a.results[k].n_sgm, b.results[k].n_sgm);
    EXPECT_EQ(a.results[k].n_events, b.results[k].n_events);
    EXPECT_EQ(a.results[k].n_bm_matches, b.results[k].n_bm_matches);
    EXPECT_EQ(a.results[k].n_bm_valid, b.results[k].n_bm_valid);
    EXPECT_EQ(a.results[k].n_fused, b.results[k].n_fused);
    EXPECT_EQ(a.results[k].map_size, b.results[k].map_size);
  }
  ASSERT_EQ(a.ref.points_ref.size(), b.ref.points_ref.size());
  ASSERT_FALSE(a.ref.points_ref.empty());
  EXPECT_EQ(std::memcmp(a.ref.points_ref.data(), b.ref.points_ref.data(), a.ref.points_ref.size() * sizeof(Vec3)), 0);
  EXPECT_EQ(std::memcmp(a.ref.inv_depth_variance.data(), b.ref.inv_depth_variance.data(),
                        a.ref.inv_depth_variance.size() * sizeof(float)),
            0);
}

INSTANTIATE_TEST_SUITE_P(Methods, MapperTest, ::testing::Values(MappingMethod::kEsvo, MappingMethod::kEsvo2),
                         [](const auto& info) { return std::string(EnumToString(info.param, MappingMethodNames())); });

TEST(Mapper, Esvo2TemporalStereoIsDeterministic) {
  // The camera moves 5 cm along y per step, so every step finds a past AA map far enough away
  // (the images are static: this exercises the temporal path and its determinism, not accuracy).
  PlaneScene s;
  MappingOptions o = Options(MappingMethod::kEsvo2);
  o.temporal_stereo = true;
  o.eta_select_points = 1.0;  // send a good share of the points to the temporal set
  auto run = [&](int threads) {
    ThreadPool pool(threads);
    std::unique_ptr<Mapper> m = Mapper::Create(o, s.rig, s.maps, s.maps, &pool, nullptr);
    std::vector<MappingResult> res;
    for (int k = 0; k < 4; ++k) {
      MappingInput in = s.Input(2'000'000'000);
      in.t_ns = 2'000'000'000 + int64_t{k} * 50'000'000;
      in.T_world_obs.translation() = Vec3(0.0, 0.05 * k, 0.0);
      res.push_back(k == 0 ? m->Initialize(in) : m->Step(in));
    }
    return std::make_pair(res, *m->reference());
  };
  const auto a = run(1), b = run(2);
  for (std::size_t k = 0; k < a.first.size(); ++k) {
    EXPECT_EQ(a.first[k].n_bm_matches, b.first[k].n_bm_matches);
    EXPECT_EQ(a.first[k].n_bm_valid, b.first[k].n_bm_valid);
    EXPECT_EQ(a.first[k].map_size, b.first[k].map_size);
  }
  ASSERT_EQ(a.second.points_ref.size(), b.second.points_ref.size());
  EXPECT_EQ(std::memcmp(a.second.points_ref.data(), b.second.points_ref.data(),
                        a.second.points_ref.size() * sizeof(Vec3)),
            0);
}

TEST(Mapper, InitializationFailsBelowThresholdAndStepNeedsIt) {
  PlaneScene s;
  MappingOptions o = Options(MappingMethod::kEsvo);
  o.sgm.min_points = 100000;
  std::unique_ptr<Mapper> m = Mapper::Create(o, s.rig, s.maps, s.maps, nullptr, nullptr);
  const MappingResult r = m->Initialize(s.Input(2'000'000'000));
  EXPECT_FALSE(r.success);
  EXPECT_GT(r.n_sgm, 0);
  EXPECT_LE(r.n_sgm, o.process_event_num + 1);  // mask: at most PROCESS_EVENT_NUM + 1 events
  EXPECT_EQ(m->reference(), nullptr);
  EXPECT_THROW(m->Step(s.Input(2'000'000'000)), InternalError);
}

TEST(Mapper, PublishingRuleAsEsvo) {
  PlaneScene s;
  MappingOptions o = Options(MappingMethod::kEsvo);
  o.publish_min_points = 0;  // ESVO's rule only
  o.fusion_strategy = FusionStrategy::kConstFrames;
  o.max_fusion_frames = 3;
  std::unique_ptr<Mapper> m = Mapper::Create(o, s.rig, s.maps, s.maps, nullptr, nullptr);
  EXPECT_TRUE(m->Initialize(s.Input(2'000'000'000)).published);  // SGM map always published
  EXPECT_FALSE(m->Step(s.Input(2'000'000'000)).published);        // window: 2 of 3 sets
  EXPECT_TRUE(m->Step(s.Input(2'000'000'000)).published);         // window full
  EXPECT_TRUE(m->Step(s.Input(2'000'000'000)).published);
  m->Reset();
  EXPECT_EQ(m->reference(), nullptr);
}

}  // namespace
}  // namespace the_sean
