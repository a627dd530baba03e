# ESVO2 (w/o IMU) mapping, DSEC zurich_city_04 (esvo2_core/cfg/mapping/mapping_dsec_AA.yaml; esvo.md 6.5, 6.6).
time_surface:
  mode: esvo2
  decay_ms: 20.0
  median_blur_kernel: 3
  os_ts_blur_size: 7         # "15 for 1 Mpx"; DSEC is VGA
adaptive_accumulation:
  cells_x: 8
  cells_y: 6
mapping:
  method: esvo2
  inv_depth_min: 0.02         # ESVO2 dsec 0.001 (1000 m); 50 m: results/mapping/README.md
  inv_depth_max: 0.25
  residual_vis_threshold: 30
  residual_vis_threshold_ln: 30
  stdvar_vis_threshold: 0.005    # ESVO2 dsec 1.0: results/mapping/README.md
  stdvar_vis_threshold_ln: 1.0
  age_vis_threshold: 1
  fusion_radius: 1
  fusion_strategy: const_frames
  max_fusion_frames: 5
  max_fusion_frames_ln: 5
  max_fusion_points: 20000
  denoising: false
  smooth_time_surface: true
  regularization: true       # ESVO2 dsec false; ESVO dsec true (20/32/32): results/mapping/README.md
  regularization_radius: 20
  regularization_min_neighbours: 32
  regularization_min_close: 32
  process_event_num: 5000
  aa_process_event_num: 5000
  aa_cells_x: 8
  aa_cells_y: 6
  eta_select_points: 0.2
  temporal_stereo: false
  temporal_min_distance_m: 0.20
  temporal_patch_rows: 5
  temporal_patch_cols: 31
  large_scale: true
  patch_width: 15
  patch_height: 7
  tdist_nu: 2.182
  tdist_scale: 17.277
  bm_min_disparity: 0
  bm_max_disparity: 150      # -> static bound <= 81
  bm_step: 1                 # ESVO2 dsec 3 (coarse-to-fine); 1 as ESVO: results/mapping/README.md
  bm_zncc_threshold: 0.1    # ESVO2 dsec 0.2; ESVO's 0.1: results/mapping/README.md
  bm_subpixel: true          # not ESVO2: results/mapping/README.md
  aa_sort_recency: true      # not ESVO2 (sample contour pixels newest first, not by count): results/mapping/README.md
  sgm:
    num_disparities: 160     # BM_max_disparity 150, rounded up to a multiple of 16
    block_size: 11
    p1: 968
    p2: 3872
    uniqueness_ratio: 11
    min_points: 500
    variance: 1.0e-6
