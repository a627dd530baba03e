// Digital twins end to end: short spans of real presets written in the real layouts, read back
// by the readers, exact ground truth.

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "testing/test_utils.hpp"
#include "the_sean/events/sequence.hpp"
#include "the_sean/events/sim/twin.hpp"
#include "the_sean/util/error.hpp"
#include "the_sean/util/fs.hpp"
#include "the_sean/util/time.hpp"

namespace the_sean {
namespace {

TwinOptions Short(const std::string& preset, double start_s, double duration_s) {
  TwinOptions o = PresetOptions(preset);
  o.data_dir = testing::SharedData("");
  o.start_s = start_s;
  o.duration_s = duration_s;
  o.threads = 2;
  o.texture.size_log2 = 10;  // smaller bank for test speed
  return o;
}

// All events of a written twin through the dataset readers.
StereoEvents ReadAll(const std::string& dir, Sequence* seq_out = nullptr) {
  const Sequence seq = OpenSequence(dir);
  auto src = seq.OpenEvents();
  StereoEvents all;
  while (src->ReadUntil(std::numeric_limits<int64_t>::max(), &all)) {
  }
  if (seq_out != nullptr) *seq_out = seq;
  return all;
}

TEST(Twin, RpgTwinRoundTripsThroughTheReaderWithExactGroundTruth) {
  testing::TempDir dir("rpg_twin");
  const TwinResult r = SimulateTwin(Short("rpg_box", 2.0, 0.3), dir.path());
  EXPECT_TRUE(FileExists(dir / "events_left.txt"));
  EXPECT_TRUE(FileExists(dir / "calib/left.yaml"));
  EXPECT_TRUE(FileExists(dir / "twin.yaml"));
  Sequence seq;
  const StereoEvents ev = ReadAll(dir.path(), &seq);
  EXPECT_EQ(static_cast<int64_t>(ev.left.size()), r.left.events);
  EXPECT_EQ(static_cast<int64_t>(ev.right.size()), r.right.events);
  ASSERT_GT(r.left.events, 10000);
  EXPECT_GT(ev.left.t_ns.front(), r.t_begin_ns);
  EXPECT_LE(ev.left.t_ns.back(), r.t_end_ns);
  // groundtruth.txt = the source poses inside the span.
  const Trajectory src = ReadTum(testing::SharedData("trajectories/rpg/box.txt")).Slice(r.t_begin_ns, r.t_end_ns);
  ASSERT_TRUE(seq.gt.has_value());
  ASSERT_EQ(seq.gt->size(), src.size());
  for (std::size_t i = 0; i < src.size(); ++i) {
    EXPECT_EQ(seq.gt->stamp_ns(i), src.stamp_ns(i));
    EXPECT_LT((seq.gt->pose(i).translation() - src.pose(i).translation()).norm(), 1e-9);
  }
  // Realistic rate for ESVO's rpg configuration: >= 1000 events per 10 ms while moving.
  EXPECT_GE(r.left.median_10ms, 1000.0);
  EXPECT_EQ(r.sim.cameras[0].aliased_renders, 0);
  EXPECT_LE(r.sim.cameras[0].max_texel_px, 0.5);
}

TEST(Twin, GroundTruthDepthLiesOnTheNearestScenePlane) {
  testing::TempDir dir("mvsec_twin");
  const TwinResult r = SimulateTwin(Short("mvsec_indoor_flying1", 5.0, 0.2), dir.path());
  EXPECT_TRUE(FileExists(dir / "indoor_flying1_data.hdf5"));
  EXPECT_TRUE(FileExists(dir / "indoor_flying1_gt.hdf5"));
  const TwinGroundTruth gt = LoadTwinGroundTruth(dir.path());
  const int64_t t = (r.t_begin_ns + r.t_end_ns) / 2 + 1234567;
  cv::Mat depth, disp;
  gt.RenderRectifiedDepth(t, &depth, &disp);
  ASSERT_EQ(depth.rows, gt.rig().rect_height);
  ASSERT_EQ(depth.cols, gt.rig().rect_width);
  const SE3 T = gt.PoseRectLeft(t);
  const Mat34& P = gt.rig().P_left;
  int hits = 0;
  for (int y = 0; y < depth.rows; y += 7) {
    for (int x = 0; x < depth.cols; x += 7) {
      const double z = depth.at<double>(y, x);
      if (z <= 0.0) continue;
      ++hits;
      EXPECT_NEAR(disp.at<double>(y, x), gt.rig().FocalBaseline() / z, 1e-9);
      // Brute force over all planes: the nearest intersection of the pixel's ray.
      const Vec3 ray_c((x - P(0, 2)) / P(0, 0), (y - P(1, 2)) / P(1, 1), 1.0);
      const Vec3 o = T.translation(), d = T.linear() * ray_c;
      double best = std::numeric_limits<double>::infinity();
      for (const auto& pl : gt.scene().planes) {
        const Vec3 n = pl.normal();
        const double den = n.dot(d);
        if (std::abs(den) < 1e-15) continue;
        const double s = n.dot(pl.origin - o) / den;
        if (s <= 0) continue;
        const Vec3 q = o + s * d - pl.origin;
        const double a = q.dot(pl.axis_u), b = q.dot(pl.axis_v);
        if (a >= 0 && a <= pl.size_u && b >= 0 && b <= pl.size_v) best = std::min(best, s);
      }
      EXPECT_NEAR(z, best, 1e-9 * best) << "pixel " << x << "," << y;
    }
  }
  EXPECT_EQ(hits, ((depth.rows + 6) / 7) * ((depth.cols + 6) / 7));  // the room encloses the flight
  // MVSEC room: depth inside the dataset's range.
  EXPECT_GE(r.depth_min_m, 0.9);
  EXPECT_LE(r.depth_max_m, 9.0);
}

TEST(Twin, DsecTwinWritesTheDsecLayoutOnTheDsecClock) {
  testing::TempDir dir("dsec_twin");
  TwinOptions o = Short("dsec_zurich_city_04a", 10.0, 0.1);
  const TwinResult r = SimulateTwin(o, dir.path());
  EXPECT_TRUE(FileExists(dir / "events/left/events.h5"));
  EXPECT_TRUE(FileExists(dir / "events/right/rectify_map.h5"));
  EXPECT_TRUE(FileExists(dir / "calibration/cam_to_cam.yaml"));
  const StereoEvents ev = ReadAll(dir.path());
  EXPECT_EQ(static_cast<int64_t>(ev.left.size()), r.left.events);
  // Seconds since UTC midnight (zurich_city_04_a is recorded around 10:08).
  EXPECT_NEAR(NsToSec(ev.left.t_ns.front()), 36472.354460 + 10.0, 0.01);
  // DSEC rates: >= 10000 events per 10 ms while driving; within the link's 50 Mev/s.
  EXPECT_GE(r.left.median_10ms, 10000.0);
  EXPECT_LE(r.left.max_10ms, 50e6 * 0.01);
  EXPECT_EQ(r.sim.cameras[0].aliased_renders, 0);
}

TEST(Twin, OutputDoesNotDependOnTheThreadCount) {
  testing::TempDir a("t1"), b("t2");
  TwinOptions o = Short("rpg_desk", 3.0, 0.15);
  o.threads = 1;
  SimulateTwin(o, a.path());
  o.threads = 2;
  SimulateTwin(o, b.path());
  for (const char* f : {"events_left.txt", "events_right.txt", "groundtruth.txt", "twin_knots.txt"}) {
    EXPECT_EQ(ReadFile(a / f), ReadFile(b / f)) << f;
  }
}

// The 8-lane (AVX2) and 4-lane (SSE2) render kernels perform the same IEEE operations per pixel:
// identical events on a tabletop and a street twin (the street has many planes per tile).
TEST(Twin, OutputDoesNotDependOnTheRenderKernelWidth) {
  if (!__builtin_cpu_supports("avx2")) GTEST_SKIP() << "no AVX2 on this CPU: only the 4-lane kernel runs";
  for (const char* preset : {"rpg_desk", "dsec_zurich_city_04b"}) {
    testing::TempDir a("lanes4"), b("lanes8");
    TwinOptions o = Short(preset, 1.0, 0.1);
    o.render.lanes = 4;
    SimulateTwin(o, a.path());
    o.render.lanes = 8;
    SimulateTwin(o, b.path());
    const StereoEvents ea = ReadAll(a.path()), eb = ReadAll(b.path());
    for (const auto& [x, y] : {std::make_pair(&ea.left, &eb.left), std::make_pair(&ea.right, &eb.right)}) {
      EXPECT_GT(x->size(), 10000u) << preset;
      EXPECT_EQ(x->t_ns, y->t_ns) << preset;
      EXPECT_EQ(x->x, y->x) << preset;
      EXPECT_EQ(x->y, y->y) << preset;
      EXPECT_EQ(x->p, y->p) << preset;
    }
  }
  TwinOptions bad = Short("rpg_desk", 1.0, 0.1);
  bad.render.lanes = 16;
  testing::TempDir c("lanes16");
  EXPECT_THROW(SimulateTwin(bad, c.path()), ConfigError);
}

TEST(Twin, ASubSpanSeesTheSameSceneAsTheWholeWindow) {
  const TwinGroundTruth* none = nullptr;
  (void)none;
  testing::TempDir a("span_a"), b("span_b");
  SimulateTwin(Short("rpg_bin", 1.0, 0.1), a.path());
  SimulateTwin(Short("rpg_bin", 6.0, 0.1), b.path());
  const TwinGroundTruth ga = LoadTwinGroundTruth(a.path()), gb = LoadTwinGroundTruth(b.path());
  ASSERT_EQ(ga.scene().planes.size(), gb.scene().planes.size());
  for (std::size_t i = 0; i < ga.scene().planes.size(); ++i) {
    EXPECT_EQ(ga.scene().planes[i].origin, gb.scene().planes[i].origin);
  }
}

TEST(Twin, RejectsAliasingTexturesAndBadSpans) {
  testing::TempDir dir("bad");
  TwinOptions o = Short("rpg_box", 0.0, 0.1);
  o.texture.texel_px = 0.7;
  EXPECT_THROW(SimulateTwin(o, dir.path()), ConfigError);
  o = Short("rpg_box", 100.0, 0.1);  // past the 15 s window
  EXPECT_THROW(SimulateTwin(o, dir.path()), ConfigError);
  EXPECT_THROW(PresetOptions("rpg_boxes"), UsageError);
  EXPECT_THROW(SimulateTwin("rpg_box", dir.path(), "scene: {no_such_key: 1}"), ConfigError);
  // A ConfigError (exit 2) whose message holds `text`, for options changed by `edit`.
  auto expect_config_error = [&](const std::function<void(TwinOptions*)>& edit, const std::string& text) {
    TwinOptions t = Short("rpg_box", 0.0, 0.1);
    edit(&t);
    try {
      SimulateTwin(t, dir.path());
      ADD_FAILURE() << "accepted: " << text;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    }
  };
  // A 1e12 m room used to hang the scene survey: scene sizes are bounded (1 km).
  expect_config_error([](TwinOptions* t) { t->scene.room_half_width_m = 1e12; }, "scene.room_half_width_m");
  // A scene without objects is a configuration error naming the option, not a data error.
  expect_config_error([](TwinOptions* t) { t->scene.num_objects = 0; }, "scene.num_objects = 0");
  // An option the preset's scene kind does not read is an error naming it, not silently ignored.
  expect_config_error([](TwinOptions* t) { t->scene.camera_height_m = 2.0; },
                      "scene.camera_height_m = 2 is not used by scene kind rpg_box");
  try {
    SimulateTwin("dsec_zurich_city_04b", dir.path(), "scene: {num_objects: 12}");
    ADD_FAILURE() << "accepted scene.num_objects for the street kind";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("scene.num_objects = 12 is not used by scene kind dsec_street"), std::string::npos) << m;
    EXPECT_NE(m.find("near_m|camera_height_m"), std::string::npos) << m;
  }
  EXPECT_THROW(SimulateTwin("mvsec_indoor_flying1", dir.path(), "scene: {target_distance_m: 2.0}"), ConfigError);
  // Options the kind reads are accepted whatever the kind (checked before anything is rendered).
  for (const TwinPreset& p : TwinPresets()) EXPECT_NO_THROW(CheckOptions(PresetOptions(p.name), "")) << p.name;
  o = Short("rpg_box", 0.0, 0.1);
  o.render.max_motion_px = 1e-300;  // did not finish a 0.05 s twin in 60 s
  EXPECT_THROW(SimulateTwin(o, dir.path()), ConfigError);
}

TEST(Twin, EstimateListsEveryPreset) {
  for (const auto& p : TwinPresets()) {
    TwinOptions o = PresetOptions(p.name);
    o.data_dir = testing::SharedData("");
    const TwinEstimate e = EstimateTwin(o);
    EXPECT_GT(e.duration_s, 2.0) << p.name;
    EXPECT_GT(e.expected_events, 1e5 * e.duration_s) << p.name;
  }
}

}  // namespace
}  // namespace the_sean
