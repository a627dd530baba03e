#include "the_sean/pipeline/presets.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "testing/test_utils.hpp"
#include "the_sean/util/error.hpp"
#include "the_sean/util/fs.hpp"

namespace the_sean {
namespace {

TEST(Presets, EveryMethodResolvesForEveryDataset) {
  const std::vector<std::string> methods = MethodNames();
  ASSERT_GE(methods.size(), 6u);
  for (const auto& m : methods) {
    for (const std::string family : {"rpg", "mvsec", "dsec"}) {
      SCOPED_TRACE(m + " / " + family);
      const ResolvedConfig c = ResolveRunOptions(m, family, {}, {});
      EXPECT_EQ(c.options.method, m);
      EXPECT_FALSE(c.sources.empty());
    }
  }
}

TEST(Presets, MethodsDefineTheirEstimatorAndPolicy) {
  const RunOptions esvo = ResolveRunOptions("esvo", "rpg", {}, {}).options;
  EXPECT_EQ(esvo.mapping.method, MappingMethod::kEsvo);
  EXPECT_EQ(esvo.time_surface.mode, TimeSurfaceMode::kEsvo);
  EXPECT_EQ(esvo.trigger.policy, PolicyKind::kFixed);
  EXPECT_FALSE(esvo.use_adaptive_accumulation);
  const RunOptions aa = ResolveRunOptions("aa-the-sean", "dsec", {}, {}).options;
  EXPECT_EQ(aa.mapping.method, MappingMethod::kEsvo2);
  EXPECT_EQ(aa.time_surface.mode, TimeSurfaceMode::kEsvo2);
  EXPECT_EQ(aa.trigger.policy, PolicyKind::kSean);
  EXPECT_TRUE(aa.use_adaptive_accumulation);
}

TEST(Presets, UnknownMethodListsAllowed) {
  try {
    ResolveRunOptions("esvo3", "rpg", {}, {});
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("esvo2"), std::string::npos) << e.what();
  }
}

TEST(Presets, SetOverridesAndStrictKeys) {
  const RunOptions o = ResolveRunOptions("esvo", "rpg", {}, {"tracking.max_iterations=7", "scheduler.tick_ms=5"}).options;
  EXPECT_EQ(o.tracking.max_iterations, 7);
  EXPECT_DOUBLE_EQ(o.scheduler.tick_ms, 5.0);
  try {
    ResolveRunOptions("esvo", "rpg", {}, {"tracking.max_iteration=7"});
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("tracking.max_iteration"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("max_iterations"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ResolveRunOptions("esvo", "rpg", {}, {"tracking.max_iterations=0"}), ConfigError);
  EXPECT_THROW(ResolveRunOptions("esvo", "rpg", {}, {"novalue"}), UsageError);
}

TEST(Presets, SizeOptionsHaveSafeUpperBounds) {
  // Options that size buffers, filters or loops: each of these values, the largest int or a huge or
  // tiny double, used to crash a run (segfault, OpenCV assertion, out of memory) or hang it; they
  // must be ConfigErrors naming the key, and the largest allowed value must resolve (a demo run at
  // each bound: pipeline/run_option_bounds).
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"time_surface.decay_ms", "1000"},           {"time_surface.median_blur_kernel", "31"},
      {"time_surface.tracking_blur_kernel", "31"}, {"time_surface.os_ts_blur_size", "63"},
      {"adaptive_accumulation.cells_x", "1024"},   {"adaptive_accumulation.cells_y", "1024"},
      {"mapping.aa_cells_x", "1024"},              {"mapping.aa_cells_y", "1024"},
      {"mapping.process_event_num", "1000000"},    {"mapping.aa_process_event_num", "1000000"},
      {"mapping.event_window_ms", "1000"},         {"mapping.virtual_view_step_ms", "1000"},
      {"mapping.bm_step", "1024"},                 {"mapping.bm_max_disparity", "4096"},
      {"mapping.regularization_radius", "64"},     {"mapping.sgm.block_size", "51"},
      {"mapping.sgm.num_disparities", "1024"},     {"mapping.patch_width", "63"},
      {"tracking.max_iterations", "1000"},         {"trigger.sean.network.cell_px", "4096"},
      {"trigger.sean.learning.replay_capacity", "100000"}, {"trigger.sean.learning.batch_size", "4096"}};
  for (const auto& [key, max_ok] : cases) {
    const bool is_double = key == "time_surface.decay_ms" || key == "mapping.event_window_ms" ||
                           key == "mapping.virtual_view_step_ms";
    for (const std::string& bad : {is_double ? std::string("1e300") : std::string("2147483647"),
                                  is_double ? std::string("1e9") : std::string("100000000")}) {
      try {
        ResolveRunOptions("aa-the-sean", "dsec", {}, {key + "=" + bad});
        ADD_FAILURE() << key << "=" << bad << " was accepted";
      } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
      }
    }
    EXPECT_NO_THROW(ResolveRunOptions("aa-the-sean", "dsec", {}, {key + "=" + max_ok})) << key << "=" << max_ok;
  }
  EXPECT_THROW(ResolveRunOptions("esvo", "rpg", {}, {"mapping.virtual_view_step_ms=1e-300"}), ConfigError);
}

TEST(Presets, ConfigFileOverlayAndErrorsNameTheFile) {
  testing::TempDir dir;
  WriteFileAtomic(dir / "a.yaml", "tracking:\n  batch_size: 123\n");
  EXPECT_EQ(ResolveRunOptions("esvo", "mvsec", {dir / "a.yaml"}, {}).options.tracking.batch_size, 123);
  WriteFileAtomic(dir / "b.yaml", "trigger:\n  policy: sometimes\n");
  try {
    ResolveRunOptions("esvo", "mvsec", {dir / "b.yaml"}, {});
    FAIL();
  } catch (const ConfigError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("b.yaml"), std::string::npos) << w;
    EXPECT_NE(w.find("trigger.policy"), std::string::npos) << w;
    EXPECT_NE(w.find("fixed|event_count|sean"), std::string::npos) << w;
  }
}

TEST(Presets, ResolvedConfigRoundTrips) {
  const RunOptions o = ResolveRunOptions("ts-the-sean", "dsec", {}, {}).options;
  RunOptions back;
  LoadOptions(YAML::Load(OptionsToYaml(o)), &back);
  EXPECT_EQ(OptionsToYaml(back), OptionsToYaml(o));
}

TEST(Presets, DatasetConfigsApplyPerFamilyAndEstimator) {
  // configs/datasets/<family>.yaml: SEAN replay 100 up to 346x260, 10 at 640x480 (sean.md).
  for (const std::string family : {"rpg", "mvsec", "dsec"}) {
    SCOPED_TRACE(family);
    const ResolvedConfig c = ResolveRunOptions("ts-the-sean", family, {}, {});
    EXPECT_EQ(c.options.trigger.sean.learning.replay_capacity, family == "dsec" ? 10 : 100);
    EXPECT_NE(std::find(c.sources.begin(), c.sources.end(), "configs/datasets/" + family + ".yaml"), c.sources.end());
    EXPECT_EQ(c.options.tracking.huber_threshold, 50.0);
    EXPECT_EQ(c.options.tracking.batch_size, 300);
  }
  // ESVO tracking: 2000 points, 10 iterations everywhere; ESVO2 rpg 20 iterations, upenn 4000 points.
  EXPECT_EQ(ResolveRunOptions("esvo", "rpg", {}, {}).options.tracking.max_iterations, 10);
  EXPECT_EQ(ResolveRunOptions("esvo2", "rpg", {}, {}).options.tracking.max_iterations, 20);
  EXPECT_EQ(ResolveRunOptions("esvo", "mvsec", {}, {}).options.tracking.max_registration_points, 2000);
  EXPECT_EQ(ResolveRunOptions("esvo2", "mvsec", {}, {}).options.tracking.max_registration_points, 4000);
  EXPECT_EQ(ResolveRunOptions("aa-the-sean", "mvsec", {}, {}).options.tracking.max_registration_points, 4000);
  EXPECT_EQ(ResolveRunOptions("esvo2", "dsec", {}, {}).options.tracking.max_iterations, 10);
  // Event-count thresholds differ per dataset; --set still wins.
  const RunOptions ec = ResolveRunOptions("ts-event-count", "dsec", {}, {"trigger.event_count.track_events=5"}).options;
  EXPECT_EQ(ec.trigger.event_count.track_events, 5);
  EXPECT_GT(ResolveRunOptions("ts-event-count", "dsec", {}, {}).options.trigger.event_count.track_events,
            ResolveRunOptions("ts-event-count", "mvsec", {}, {}).options.trigger.event_count.track_events);
}

TEST(SequenceConfigs, AllTwelvePaperSequencesLoad) {
  const std::vector<std::string> names = SequenceConfigNames();
  EXPECT_EQ(names.size(), 12u);
  for (const auto& n : names) {
    SCOPED_TRACE(n);
    const SequenceConfig c = LoadSequenceConfig(n);
    EXPECT_EQ(c.name, n);
    EXPECT_EQ(c.twin_preset, n);
    EXPECT_FALSE(c.paper_name.empty());
  }
  const SequenceConfig d = LoadSequenceConfig("dsec_zurich_city_04a");
  EXPECT_TRUE(d.window_absolute);
  EXPECT_NEAR(d.window_start_s, 36472.35446, 1e-6);
  EXPECT_THROW(LoadSequenceConfig("rpg_boxes"), UsageError);
}

}  // namespace
}  // namespace the_sean
