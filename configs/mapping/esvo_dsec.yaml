# ESVO mapping, DSEC zurich_city_04 (esvo_core/cfg/mapping/mapping_dsec.yaml; esvo.md 6.3).
time_surface:
  mode: esvo
  decay_ms: 30.0
  median_blur_kernel: 3
  tracking_blur_kernel: 5
mapping:
  method: esvo
  inv_depth_min: 0.02         # ESVO dsec 0.001 (1000 m); 50 m: results/mapping/README.md
  inv_depth_max: 0.25
  residual_vis_threshold: 30
  stdvar_vis_threshold: 0.005    # ESVO dsec 1.0 (no culling); ~1.7 px disparity: results/mapping/README.md
  age_vis_threshold: 1
  fusion_radius: 1
  fusion_strategy: const_frames
  max_fusion_frames: 5
  max_fusion_points: 20000
  denoising: false
  smooth_time_surface: true
  regularization: true
  regularization_radius: 20
  regularization_min_neighbours: 32
  regularization_min_close: 32
  process_event_num: 10000
  event_window_ms: 10.0
  virtual_view_step_ms: 0.05
  patch_width: 15
  patch_height: 7
  tdist_nu: 2.182
  tdist_scale: 17.277
  refine_iterations: 10
  bm_min_disparity: 0        # -> effective [0, 80]
  bm_max_disparity: 150
  bm_step: 1
  bm_zncc_threshold: 0.1
  sgm:
    num_disparities: 48      # ESVO's code constant, also on DSEC
    block_size: 11
    p1: 968
    p2: 3872
    uniqueness_ratio: 11
    min_points: 500
    mask_window_ms: 2.0
    variance: 1.0e-6
