// configs/mapping/{esvo,esvo2}_{rpg,mvsec,dsec}.yaml load strictly into the options structs the
// run command overlays (sections time_surface, adaptive_accumulation, mapping) and carry the
// published per-dataset parameters (esvo.md 6.3, 6.6).

#include <gtest/gtest.h>

#include "testing/test_utils.hpp"
#include "the_sean/mapping/mapping_options.hpp"
#include "the_sean/representation/adaptive_accumulation.hpp"
#include "the_sean/representation/time_surface.hpp"

namespace the_sean {
namespace {

struct MappingPreset {
  static constexpr bool kIsOptions = true;
  TimeSurfaceOptions time_surface;
  AdaptiveAccumulationOptions adaptive_accumulation;
  MappingOptions mapping;
  template <class V>
  void Visit(V& v) {
    v("time_surface", time_surface);
    v("adaptive_accumulation", adaptive_accumulation);
    v("mapping", mapping);
  }
  void Check(const std::string&) const {}
};

MappingPreset Load(const std::string& name) {
  MappingPreset p;
  LoadOptionsFile(testing::SourcePath("configs/mapping/" + name + ".yaml"), &p);
  CheckOptions(p);
  return p;
}

TEST(MappingConfigs, AllLoadStrictlyAndCheck) {
  for (const char* m : {"esvo", "esvo2"}) {
    for (const char* d : {"rpg", "mvsec", "dsec"}) {
      const std::string name = std::string(m) + "_" + d;
      SCOPED_TRACE(name);
      MappingPreset p;
      ASSERT_NO_THROW(p = Load(name));
      EXPECT_EQ(EnumToString(p.mapping.method, MappingMethodNames()), std::string(m));
      EXPECT_EQ(EnumToString(p.time_surface.mode, TimeSurfaceModeNames()), std::string(m));
      EXPECT_EQ(p.time_surface.decay_ms, std::string(m) == "esvo" ? 30.0 : 20.0);
      EXPECT_EQ(p.mapping.sgm.num_disparities % 16, 0);
      EXPECT_EQ(p.mapping.patch_width, 15);
      EXPECT_EQ(p.mapping.patch_height, 7);
    }
  }
}

TEST(MappingConfigs, PublishedPerDatasetValues) {
  const MappingPreset er = Load("esvo_rpg"), em = Load("esvo_mvsec"), ed = Load("esvo_dsec");
  EXPECT_EQ(er.mapping.process_event_num, 1000);
  EXPECT_EQ(er.mapping.stdvar_vis_threshold, 0.015);
  EXPECT_TRUE(er.mapping.denoising);
  EXPECT_EQ(er.mapping.tdist_nu, 2.1897);
  EXPECT_EQ(em.mapping.inv_depth_min, 0.16);
  // Deviations from ESVO upenn (regularisation off, sigma 0.15), measured in results/mapping/README.md.
  EXPECT_TRUE(em.mapping.regularization);
  EXPECT_EQ(em.mapping.stdvar_vis_threshold, 0.015);
  EXPECT_EQ(em.mapping.max_fusion_points, 3000);
  EXPECT_EQ(ed.mapping.process_event_num, 10000);
  EXPECT_EQ(ed.mapping.fusion_strategy, FusionStrategy::kConstFrames);
  EXPECT_EQ(ed.mapping.max_fusion_frames, 5);
  EXPECT_EQ(ed.mapping.regularization_radius, 20);
  EXPECT_TRUE(ed.mapping.smooth_time_surface);

  const MappingPreset xr = Load("esvo2_rpg"), xm = Load("esvo2_mvsec"), xd = Load("esvo2_dsec");
  EXPECT_EQ(xr.mapping.bm_zncc_threshold, 0.3);
  EXPECT_EQ(xr.mapping.aa_cells_x, 4);
  EXPECT_EQ(xr.mapping.aa_cells_y, 3);
  EXPECT_EQ(xr.mapping.sgm.min_points, 1500);
  EXPECT_EQ(xr.mapping.age_vis_threshold, 2);
  EXPECT_EQ(xm.mapping.process_event_num, 3000);
  EXPECT_EQ(xm.mapping.aa_cells_x, 8);
  EXPECT_EQ(xd.mapping.bm_step, 1);  // ESVO2 dsec: 3 (results/mapping/README.md)
  EXPECT_EQ(xd.mapping.eta_select_points, 0.2);
  EXPECT_TRUE(xd.mapping.large_scale);
  EXPECT_EQ(xd.mapping.sgm.num_disparities, 160);
  EXPECT_EQ(xd.adaptive_accumulation.cells_x, 8);
}

TEST(MappingConfigs, UnknownKeyIsAnError) {
  MappingPreset p;
  const YAML::Node n = YAML::Load("mapping:\n  bm_zncc_treshold: 0.1\n");
  EXPECT_THROW(LoadOptions(n, &p), ConfigError);
}

}  // namespace
}  // namespace the_sean
