#include "the_sean/mapping/mapping_options.hpp"

namespace the_sean {

const EnumNames<MappingMethod>& MappingMethodNames() {
  static const EnumNames<MappingMethod> names = {{MappingMethod::kEsvo, "esvo"}, {MappingMethod::kEsvo2, "esvo2"}};
  return names;
}

const EnumNames<FusionStrategy>& FusionStrategyNames() {
  static const EnumNames<FusionStrategy> names = {{FusionStrategy::kConstPoints, "const_points"},
                                                  {FusionStrategy::kConstFrames, "const_frames"}};
  return names;
}

void SgmOptions::Check(const std::string& path) const {
  TSB_CHECK_OPTION(num_disparities > 0 && num_disparities <= 1024 && num_disparities % 16 == 0, path, num_disparities,
                   "a multiple of 16 in [16, 1024] (cv::StereoSGBM)");
  TSB_CHECK_ODD_RANGE(path, block_size, 1, 51);
  TSB_CHECK_GE(path, p1, 0);
  TSB_CHECK_OPTION(p2 > p1, path, p2, "> p1");
  TSB_CHECK_RANGE(path, uniqueness_ratio, 0, 100);
  TSB_CHECK_GE(path, min_points, 1);
  TSB_CHECK_GT(path, mask_window_ms, 0.0);
  TSB_CHECK_GT(path, variance, 0.0);
}

void MappingOptions::Check(const std::string& path) const {
  TSB_CHECK_GT(path, inv_depth_min, 0.0);
  TSB_CHECK_OPTION(inv_depth_max > inv_depth_min, path, inv_depth_max, "> inv_depth_min");
  // Upper bounds: far beyond every published setting (ESVO/ESVO2 use 1000-10000 events, 10 ms,
  // patches up to 31 px, disparities up to 150, radius 20), below sizes whose buffers or loops fail.
  TSB_CHECK_RANGE(path, process_event_num, 1, 1000000);
  TSB_CHECK_OPTION(event_window_ms > 0.0 && event_window_ms <= 1000.0, path, event_window_ms, "in (0, 1000] ms");
  TSB_CHECK_RANGE(path, max_involved_events, 1, 10000000);
  TSB_CHECK_RANGE(path, virtual_view_step_ms, 0.01, 1000.0);
  TSB_CHECK_ODD_RANGE(path, patch_width, 3, 63);
  TSB_CHECK_ODD_RANGE(path, patch_height, 1, 63);
  TSB_CHECK_GE(path, bm_min_disparity, 0);
  TSB_CHECK_OPTION(bm_max_disparity > bm_min_disparity && bm_max_disparity <= 4096, path, bm_max_disparity,
                   "> bm_min_disparity and <= 4096");
  TSB_CHECK_RANGE(path, bm_step, 1, 1024);
  TSB_CHECK_RANGE(path, bm_zncc_threshold, 0.0, 1.0);
  TSB_CHECK_OPTION(bm_uniqueness >= 0.0 && bm_uniqueness < 1.0, path, bm_uniqueness, "in [0, 1)");
  TSB_CHECK_GE(path, bm_lr_tolerance, -1);
  TSB_CHECK_GT(path, residual_vis_threshold, 0.0);
  TSB_CHECK_GT(path, stdvar_vis_threshold, 0.0);
  TSB_CHECK_GE(path, age_vis_threshold, 0);
  TSB_CHECK_RANGE(path, fusion_radius, 0, 16);
  TSB_CHECK_GE(path, max_fusion_frames, 1);
  TSB_CHECK_GE(path, max_fusion_points, 1);
  TSB_CHECK_GT(path, tdist_nu, 2.0);
  TSB_CHECK_GT(path, tdist_scale, 0.0);
  TSB_CHECK_GE(path, refine_iterations, 0);
  TSB_CHECK_RANGE(path, regularization_radius, 1, 64);
  TSB_CHECK_GE(path, regularization_min_neighbours, 0);
  TSB_CHECK_GE(path, regularization_min_close, 0);
  TSB_CHECK_RANGE(path, aa_cells_x, 1, 1024);
  TSB_CHECK_RANGE(path, aa_cells_y, 1, 1024);
  TSB_CHECK_GT(path, eta_select_points, 0.0);
  TSB_CHECK_GT(path, temporal_min_distance_m, 0.0);
  TSB_CHECK_GE(path, publish_min_points, 0);
  TSB_CHECK_RANGE(path, aa_process_event_num, 1, 1000000);
  TSB_CHECK_GE(path, min_step_points, 0);
  TSB_CHECK_ODD_RANGE(path, temporal_patch_rows, 1, 63);
  TSB_CHECK_ODD_RANGE(path, temporal_patch_cols, 3, 63);
  TSB_CHECK_GT(path, residual_vis_threshold_ln, 0.0);
  TSB_CHECK_GT(path, stdvar_vis_threshold_ln, 0.0);
  TSB_CHECK_GE(path, max_fusion_frames_ln, 1);
}

}  // namespace the_sean
