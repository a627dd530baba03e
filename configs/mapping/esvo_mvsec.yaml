# ESVO mapping, MVSEC indoor_flying DAVIS346 ("upenn": esvo_core/cfg/mapping/mapping_upenn.yaml; esvo.md 6.3).
time_surface:
  mode: esvo
  decay_ms: 30.0
  median_blur_kernel: 3
  tracking_blur_kernel: 5
mapping:
  method: esvo
  inv_depth_min: 0.16
  inv_depth_max: 1.0
  residual_vis_threshold: 20
  stdvar_vis_threshold: 0.015    # ESVO upenn 0.15; rpg's 0.015 (~0.3 px disparity here): results/mapping/README.md
  age_vis_threshold: 1
  fusion_radius: 0
  fusion_strategy: const_points
  max_fusion_frames: 40
  max_fusion_points: 3000
  denoising: false
  smooth_time_surface: false
  regularization: true           # ESVO upenn false; rpg/DSEC true: results/mapping/README.md
  regularization_radius: 5
  regularization_min_neighbours: 8
  regularization_min_close: 8
  process_event_num: 1000
  event_window_ms: 10.0
  virtual_view_step_ms: 0.05
  patch_width: 15
  patch_height: 7
  tdist_nu: 2.182
  tdist_scale: 17.277
  refine_iterations: 10
  bm_min_disparity: 1        # -> effective [3, 20]
  bm_max_disparity: 40
  bm_step: 1
  bm_zncc_threshold: 0.1
  sgm:
    num_disparities: 48
    block_size: 11
    p1: 968
    p2: 3872
    uniqueness_ratio: 11
    min_points: 500
    mask_window_ms: 2.0
    variance: 1.0e-6
