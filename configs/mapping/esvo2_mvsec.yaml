# ESVO2 (w/o IMU) mapping, MVSEC indoor_flying (esvo2_core/cfg/mapping/mapping_upenn_AA.yaml; esvo.md 6.5, 6.6).
time_surface:
  mode: esvo2
  decay_ms: 20.0
  median_blur_kernel: 3
  os_ts_blur_size: 7
adaptive_accumulation:
  cells_x: 8
  cells_y: 6
mapping:
  method: esvo2
  inv_depth_min: 0.16
  inv_depth_max: 1.0
  residual_vis_threshold: 20
  residual_vis_threshold_ln: 30
  stdvar_vis_threshold: 0.02     # ESVO2 upenn 0.15: results/mapping/README.md
  stdvar_vis_threshold_ln: 1.0
  age_vis_threshold: 1
  fusion_radius: 0
  fusion_strategy: const_points
  max_fusion_frames: 40
  max_fusion_frames_ln: 40
  max_fusion_points: 8000
  denoising: false
  smooth_time_surface: false
  regularization: true
  regularization_radius: 5
  regularization_min_neighbours: 8
  regularization_min_close: 8
  process_event_num: 3000
  aa_process_event_num: 3000
  aa_cells_x: 8
  aa_cells_y: 6
  eta_select_points: 0.1
  temporal_stereo: false
  temporal_min_distance_m: 0.04
  temporal_patch_rows: 5
  temporal_patch_cols: 31
  large_scale: false
  patch_width: 15
  patch_height: 7
  tdist_nu: 2.182
  tdist_scale: 17.277
  bm_min_disparity: 1
  bm_max_disparity: 40
  bm_step: 1
  bm_zncc_threshold: 0.1
  bm_subpixel: true          # not ESVO2: results/mapping/README.md
  # aa_sort_recency (contour pixels newest first) raises within-10 % with GT poses (94.9 -> 96.7 %)
  # but made the full-twin pipeline worse on all three indoor_flying twins (APE 5.8/5.7/5.6 ->
  # 6.3/8.3/10.1 cm, results/twins-full-head), so MVSEC keeps ESVO2's count order.
  aa_sort_recency: false
  sgm:
    num_disparities: 48
    block_size: 11
    p1: 968
    p2: 3872
    uniqueness_ratio: 11
    min_points: 500
    variance: 1.0e-6
