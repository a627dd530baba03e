#pragma once
/// \file
/// Options of ESVO / ESVO2 mapping (esvo.md 6.3 / 6.6). Defaults are ESVO's rpg values; the
/// per-dataset presets live in configs/.

#include <string>

#include "the_sean/util/config.hpp"

namespace the_sean {

enum class MappingMethod { kEsvo, kEsvo2 };
const EnumNames<MappingMethod>& MappingMethodNames();  // esvo|esvo2
enum class FusionStrategy { kConstPoints, kConstFrames };
const EnumNames<FusionStrategy>& FusionStrategyNames();  // const_points|const_frames

struct SgmOptions {
  static constexpr bool kIsOptions = true;
  int num_disparities = 48;      ///< cv::StereoSGBM numDisparities (multiple of 16)
  int block_size = 11;           ///< SGBM block size [px]
  int p1 = 968;                  ///< 8 * 1 * 11^2
  int p2 = 3872;                 ///< 32 * 1 * 11^2
  int uniqueness_ratio = 11;     ///< [%]
  int min_points = 500;          ///< success threshold (INIT_SGM_DP_NUM_THRESHOLD)
  double mask_window_ms = 2.0;   ///< events of the last window form the edge mask [ms]

  template <class V>
  void Visit(V& v) {
    v("num_disparities", num_disparities);
    v("block_size", block_size);
    v("p1", p1);
    v("p2", p2);
    v("uniqueness_ratio", uniqueness_ratio);
    v("min_points", min_points);
    v("mask_window_ms", mask_window_ms);
  }
  void Check(const std::string& path) const;
};

struct MappingOptions {
  static constexpr bool kIsOptions = true;
  MappingMethod method = MappingMethod::kEsvo;   ///< esvo|esvo2
  double inv_depth_min = 0.2;        ///< [1/m] (invDepth_min_range)
  double inv_depth_max = 2.0;        ///< [1/m] (invDepth_max_range)
  int process_event_num = 1000;      ///< events / points per mapping step (PROCESS_EVENT_NUM)
  double event_window_ms = 10.0;     ///< events are taken from the last window [ms]
  bool denoising = true;             ///< 3x3 median event denoising (ESVO rpg)
  int patch_width = 15;              ///< BM patch width [px] (patch_size_X)
  int patch_height = 7;              ///< BM patch height [px] (patch_size_Y)
  int bm_min_disparity = 1;          ///< [px]
  int bm_max_disparity = 40;         ///< [px]
  int bm_step = 1;                   ///< coarse search step [px]
  double bm_zncc_threshold = 0.1;    ///< accept if 0.5 (1 - ZNCC) <= this
  double residual_vis_threshold = 20;  ///< culling: per-pixel residual [TS units]
  double stdvar_vis_threshold = 0.015; ///< culling: max sigma of the inverse depth [1/m]
  int age_vis_threshold = 1;         ///< min fusions for a point to be kept when cleaning
  int fusion_radius = 0;             ///< 0: 2x2 target block, > 0: 3x3
  FusionStrategy fusion_strategy = FusionStrategy::kConstPoints;  ///< const_points|const_frames
  int max_fusion_frames = 40;        ///< window of point sets (const_frames)
  int max_fusion_points = 5000;      ///< window of points (const_points keeps <= 1.5x)
  double tdist_nu = 2.1897;          ///< Student-t degrees of freedom
  double tdist_scale = 16.6397;      ///< Student-t scale [TS units]
  int refine_iterations = 10;        ///< inverse-depth LM iterations (ITERATION_OPTIMIZATION)
  bool smooth_time_surface = false;  ///< 5x5 Gaussian on the TS before BM
  bool regularization = true;        ///< ESVO depth regularisation
  int regularization_radius = 5;     ///< [px]
  int regularization_min_neighbours = 8;
  int regularization_min_close = 8;
  SgmOptions sgm;
  // ESVO2 only
  int aa_cells_x = 4;                ///< contour sampling cells (ESVO2 x_patches)
  int aa_cells_y = 3;                ///< (y_patches)
  double eta_select_points = 0.1;    ///< |du|/|dv| below this -> near-horizontal edge (temporal set)
  bool temporal_stereo = false;      ///< ESVO2 temporal stereo for near-horizontal edges
  double temporal_min_distance_m = 0.04;  ///< baseline to the past frame (distance_from_last_frame)
  bool large_scale = false;          ///< ESVO2 DSEC: fuse only every 4th static set

  template <class V>
  void Visit(V& v) {
    v.Enum("method", method, MappingMethodNames());
    v("inv_depth_min", inv_depth_min);
    v("inv_depth_max", inv_depth_max);
    v("process_event_num", process_event_num);
    v("event_window_ms", event_window_ms);
    v("denoising", denoising);
    v("patch_width", patch_width);
    v("patch_height", patch_height);
    v("bm_min_disparity", bm_min_disparity);
    v("bm_max_disparity", bm_max_disparity);
    v("bm_step", bm_step);
    v("bm_zncc_threshold", bm_zncc_threshold);
    v("residual_vis_threshold", residual_vis_threshold);
    v("stdvar_vis_threshold", stdvar_vis_threshold);
    v("age_vis_threshold", age_vis_threshold);
    v("fusion_radius", fusion_radius);
    v.Enum("fusion_strategy", fusion_strategy, FusionStrategyNames());
    v("max_fusion_frames", max_fusion_frames);
    v("max_fusion_points", max_fusion_points);
    v("tdist_nu", tdist_nu);
    v("tdist_scale", tdist_scale);
    v("refine_iterations", refine_iterations);
    v("smooth_time_surface", smooth_time_surface);
    v("regularization", regularization);
    v("regularization_radius", regularization_radius);
    v("regularization_min_neighbours", regularization_min_neighbours);
    v("regularization_min_close", regularization_min_close);
    v("sgm", sgm);
    v("aa_cells_x", aa_cells_x);
    v("aa_cells_y", aa_cells_y);
    v("eta_select_points", eta_select_points);
    v("temporal_stereo", temporal_stereo);
    v("temporal_min_distance_m", temporal_min_distance_m);
    v("large_scale", large_scale);
  }
  void Check(const std::string& path) const;
};

}  // namespace the_sean
