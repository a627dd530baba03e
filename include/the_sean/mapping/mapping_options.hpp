#pragma once
/// \file
/// Options of ESVO / ESVO2 mapping (esvo.md 6.3 / 6.6). Defaults are ESVO's rpg values; the
/// per-dataset presets live in configs/.

#include <cstdint>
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
  double mask_window_ms = 2.0;   ///< events of the last window form the edge mask [ms] (esvo)
  double variance = 1e-6;        ///< inverse-depth variance given to SGM points [1/m^2] (0.001^2)

  template <class V>
  void Visit(V& v) {
    v("num_disparities", num_disparities);
    v("block_size", block_size);
    v("p1", p1);
    v("p2", p2);
    v("uniqueness_ratio", uniqueness_ratio);
    v("min_points", min_points);
    v("mask_window_ms", mask_window_ms);
    v("variance", variance);
  }
  void Check(const std::string& path) const;
};

struct MappingOptions {
  static constexpr bool kIsOptions = true;
  MappingMethod method = MappingMethod::kEsvo;   ///< esvo|esvo2
  double inv_depth_min = 0.2;        ///< [1/m] (invDepth_min_range)
  double inv_depth_max = 2.0;        ///< [1/m] (invDepth_max_range)
  int process_event_num = 1000;      ///< events / points per mapping step (PROCESS_EVENT_NUM)
  double event_window_ms = 10.0;     ///< esvo: events are taken from the last window [ms] (10 BM_half_slice)
  int max_involved_events = 10000;   ///< esvo: cap of the window's event list (MAX_NUM_Event_INVOLVED)
  double virtual_view_step_ms = 0.05;  ///< esvo: pose sampling of the per-event virtual views [ms]
  bool denoising = true;             ///< 3x3 median event denoising (ESVO rpg)
  int patch_width = 15;              ///< BM patch width [px] (patch_size_X)
  int patch_height = 7;              ///< BM patch height [px] (patch_size_Y)
  int bm_min_disparity = 1;          ///< [px] (esvo2 static BM starts at 1 regardless, as ESVO2)
  int bm_max_disparity = 40;         ///< [px]
  int bm_step = 1;                   ///< coarse search step [px]
  double bm_zncc_threshold = 0.1;    ///< accept if 0.5 (1 - ZNCC) <= this
  /// esvo2: start from the parabolic sub-pixel disparity of the BM costs instead of the integer
  /// one (not ESVO2, whose variance-only evaluation keeps integer disparities; see
  /// results/mapping/README.md). esvo refines rho by LM and ignores it.
  bool bm_subpixel = false;
  /// Uniqueness test on the BM cost curve (not ESVO/ESVO2; 0 = off): the best cost must be this
  /// fraction below every candidate more than 1 px away (cv::StereoSGBM's uniquenessRatio rule).
  double bm_uniqueness = 0.0;
  /// Left-right consistency of BM matches (not ESVO/ESVO2; -1 = off): the matched right patch is
  /// matched back along the left line and must land within this many px of the forward disparity.
  int bm_lr_tolerance = -1;
  double residual_vis_threshold = 20;  ///< culling: per-pixel residual [TS units]
  double stdvar_vis_threshold = 0.015; ///< culling: max sigma of the inverse depth [1/m]
  int age_vis_threshold = 1;         ///< min fusions for a point to be kept when cleaning
  int fusion_radius = 0;             ///< 0: 2x2 target block, > 0: 3x3
  FusionStrategy fusion_strategy = FusionStrategy::kConstPoints;  ///< const_points|const_frames
  int max_fusion_frames = 40;        ///< window of point sets (const_frames)
  int max_fusion_points = 5000;      ///< window of points (const_points keeps <= 1.5x)
  double tdist_nu = 2.1897;          ///< Student-t degrees of freedom
  double tdist_scale = 16.6397;      ///< Student-t scale [TS units]
  int refine_iterations = 10;        ///< esvo: inverse-depth LM iterations (ITERATION_OPTIMIZATION)
  bool smooth_time_surface = false;  ///< 5x5 Gaussian on the TS before BM
  bool regularization = true;        ///< ESVO depth regularisation
  int regularization_radius = 5;     ///< [px]
  int regularization_min_neighbours = 8;  ///< more valid neighbours than this are needed
  int regularization_min_close = 8;  ///< more compatible neighbours than this are needed
  /// Regularisation also moves the published points (p_cam from the regularised inverse depth)
  /// and drops the points it invalidates. false = ESVO, where it only edits invDepth and the
  /// published cloud (built from p_cam of every element) is unaffected.
  bool regularization_updates_map = true;
  /// Clean the depth frame once the initial SGM set has left the fusion window, in addition to
  /// ESVO's condition (window holds >= max_fusion_frames sets), which const_points windows of a
  /// few hundred points per set never meet. false = ESVO's condition only.
  bool clean_after_sgm_leaves = true;
  /// Also publish a step's map when ESVO's window condition (esvo.md 3.7) is not met -- while the
  /// window fills up after initialisation -- if it holds at least this many points, so tracking
  /// gets references at the current pose early. 0 = ESVO's publishing rule only.
  int publish_min_points = 500;
  SgmOptions sgm;
  // ESVO2 only
  int aa_process_event_num = 1000;   ///< contour points sampled per AA render (PROCESS_EVENT_NUM_AA)
  int aa_cells_x = 4;                ///< contour sampling cells (ESVO2 x_patches)
  int aa_cells_y = 3;                ///< (y_patches)
  /// esvo2: sort each cell's contour pixels by their rectified left TS (newest first, ESVO's
  /// newest-events rule) instead of by AA count (ESVO2). ESVO2 matches every point at the
  /// observation pose, so older contour pixels (and TS trails) carry the motion since their
  /// events into the map. false = ESVO2.
  bool aa_sort_recency = false;
  int min_step_points = 100;         ///< skip the step if fewer sampled points (ESVO2 dataTransferring)
  int64_t sampling_seed = 1;         ///< seed of the per-cell shuffle (ESVO2 uses unseeded random_shuffle)
  double eta_select_points = 0.1;    ///< |du|/|dv| below this -> near-horizontal edge (temporal set)
  bool temporal_stereo = false;      ///< ESVO2 temporal stereo for near-horizontal edges
  double temporal_min_distance_m = 0.04;  ///< baseline to the past frame (distance_from_last_frame)
  int temporal_patch_rows = 7;       ///< temporal BM patch rows (patch_size_X_2)
  int temporal_patch_cols = 21;      ///< temporal BM patch cols (patch_size_Y_2)
  double residual_vis_threshold_ln = 30;  ///< culling of temporal points (large_scale only, as ESVO2)
  double stdvar_vis_threshold_ln = 0.1;   ///< [1/m]
  int max_fusion_frames_ln = 40;     ///< window of temporal point sets
  bool large_scale = false;          ///< ESVO2 DSEC: fuse only every 4th static set

  template <class V>
  void Visit(V& v) {
    v.Enum("method", method, MappingMethodNames());
    v("inv_depth_min", inv_depth_min);
    v("inv_depth_max", inv_depth_max);
    v("process_event_num", process_event_num);
    v("event_window_ms", event_window_ms);
    v("max_involved_events", max_involved_events);
    v("virtual_view_step_ms", virtual_view_step_ms);
    v("denoising", denoising);
    v("patch_width", patch_width);
    v("patch_height", patch_height);
    v("bm_min_disparity", bm_min_disparity);
    v("bm_max_disparity", bm_max_disparity);
    v("bm_step", bm_step);
    v("bm_zncc_threshold", bm_zncc_threshold);
    v("bm_subpixel", bm_subpixel);
    v("bm_uniqueness", bm_uniqueness);
    v("bm_lr_tolerance", bm_lr_tolerance);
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
    v("regularization_updates_map", regularization_updates_map);
    v("clean_after_sgm_leaves", clean_after_sgm_leaves);
    v("publish_min_points", publish_min_points);
    v("sgm", sgm);
    v("aa_process_event_num", aa_process_event_num);
    v("aa_cells_x", aa_cells_x);
    v("aa_cells_y", aa_cells_y);
    v("aa_sort_recency", aa_sort_recency);
    v("min_step_points", min_step_points);
    v("sampling_seed", sampling_seed);
    v("eta_select_points", eta_select_points);
    v("temporal_stereo", temporal_stereo);
    v("temporal_min_distance_m", temporal_min_distance_m);
    v("temporal_patch_rows", temporal_patch_rows);
    v("temporal_patch_cols", temporal_patch_cols);
    v("residual_vis_threshold_ln", residual_vis_threshold_ln);
    v("stdvar_vis_threshold_ln", stdvar_vis_threshold_ln);
    v("max_fusion_frames_ln", max_fusion_frames_ln);
    v("large_scale", large_scale);
  }
  void Check(const std::string& path) const;
};

}  // namespace the_sean
