# ESVO mapping, RPG stereo DAVIS240C (esvo_core/cfg/mapping/mapping_rpg.yaml, time_surface/ts_parameters.yaml;
# esvo.md 6.2, 6.3). Keys not listed keep the in-class defaults (ESVO's code constants).
# mapping_rate_hz 20 is the scheduler's (trigger.fixed.map_every_ticks 5 at 10 ms ticks).
time_surface:
  mode: esvo
  decay_ms: 30.0             # decay_ms
  median_blur_kernel: 3      # median_blur_kernel_size 1 -> 3x3
  tracking_blur_kernel: 5    # tracking kernelSize
mapping:
  method: esvo
  inv_depth_min: 0.2         # invDepth_min_range
  inv_depth_max: 2.0         # invDepth_max_range
  residual_vis_threshold: 20
  stdvar_vis_threshold: 0.015
  age_vis_threshold: 1
  fusion_radius: 0
  fusion_strategy: const_points
  max_fusion_frames: 40      # maxNumFusionFrames
  max_fusion_points: 5000    # maxNumFusionPoints
  denoising: true            # Denoising
  smooth_time_surface: false # SmoothTimeSurface
  regularization: true       # Regularization (radius/minNeigh/minClose: code defaults)
  regularization_radius: 5
  regularization_min_neighbours: 8
  regularization_min_close: 8
  process_event_num: 1000    # PROCESS_EVENT_NUM
  event_window_ms: 10.0      # 10 * BM_half_slice_thickness (0.001 s)
  virtual_view_step_ms: 0.05 # 0.05 * BM_half_slice_thickness
  patch_width: 15            # patch_size_X
  patch_height: 7            # patch_size_Y
  tdist_nu: 2.1897           # Tdist_nu (LSnorm Tdist; Tdist_stdvar 56.5347 is derived)
  tdist_scale: 16.6397       # Tdist_scale
  refine_iterations: 10      # ITERATION_OPTIMIZATION (not in the yaml: code default)
  bm_min_disparity: 1        # BM_min_disparity -> effective [4, 40]
  bm_max_disparity: 40       # BM_max_disparity
  bm_step: 1                 # BM_step
  bm_zncc_threshold: 0.1     # BM_ZNCC_Threshold
  sgm:
    num_disparities: 48      # 16 * 3 (code)
    block_size: 11
    p1: 968
    p2: 3872
    uniqueness_ratio: 11
    min_points: 500          # INIT_SGM_DP_NUM_THRESHOLD
    mask_window_ms: 2.0      # 2 * BM_half_slice_thickness
    variance: 1.0e-6
