# ESVO2 (w/o IMU) mapping, RPG (esvo2_core/cfg/mapping/mapping_rpg_AA.yaml,
# image_representation/cfg/image_representation_fast.yaml; esvo.md 6.5, 6.6).
# ESVO2 maps rpg at mapping_rate_hz 10: the scheduler's trigger.fixed.map_every_ticks 10.
time_surface:
  mode: esvo2
  decay_ms: 20.0             # decay_ms
  median_blur_kernel: 3      # median_blur_kernel_size 1
  os_ts_blur_size: 7         # blur_size
adaptive_accumulation:
  cells_x: 8                 # x_patches (representation node)
  cells_y: 6                 # y_patches
mapping:
  method: esvo2
  inv_depth_min: 0.2
  inv_depth_max: 2.0
  residual_vis_threshold: 30
  residual_vis_threshold_ln: 30
  stdvar_vis_threshold: 0.1
  stdvar_vis_threshold_ln: 0.1
  age_vis_threshold: 2
  fusion_radius: 0
  fusion_strategy: const_points
  max_fusion_frames: 40
  max_fusion_frames_ln: 40
  max_fusion_points: 8000
  denoising: true
  smooth_time_surface: true
  regularization: true       # RegularizationRadius/MinNeighbours/MinCloseNeighbours: code defaults 5/8/8
  regularization_radius: 5
  regularization_min_neighbours: 8
  regularization_min_close: 8
  process_event_num: 6000    # PROCESS_EVENT_NUM
  aa_process_event_num: 6000 # PROCESS_EVENT_NUM_AA
  aa_cells_x: 4              # x_patches (mapping)
  aa_cells_y: 3              # y_patches (mapping)
  eta_select_points: 0.1     # eta_for_select_points (select_points_from_AA: true)
  temporal_stereo: false     # measured: see results/mapping/README.md
  temporal_min_distance_m: 0.04  # distance_from_last_frame
  temporal_patch_rows: 7     # patch_size_X_2
  temporal_patch_cols: 21    # patch_size_Y_2
  large_scale: false
  patch_width: 15
  patch_height: 7
  tdist_nu: 2.182
  tdist_scale: 17.277
  bm_min_disparity: 1
  bm_max_disparity: 40
  bm_step: 1
  bm_zncc_threshold: 0.3
  sgm:
    num_disparities: 48      # BM_max_disparity 40, rounded up to a multiple of 16
    block_size: 11
    p1: 968
    p2: 3872
    uniqueness_ratio: 11
    min_points: 1500         # INIT_SGM_DP_NUM_THRESHOLD
    variance: 1.0e-6
