# resolved configuration of: the_sean_bench run, sources applied in order:
# configs/methods/aa-the-sean.yaml, configs/mapping/esvo2_mvsec.yaml, configs/datasets/mvsec.yaml, configs/datasets/mvsec_esvo2.yaml
# sequence: /work/tw/full/mvsec_indoor_flying1  seed: 0  threads: 2
method: "aa-the-sean"
use_adaptive_accumulation: true
scheduler:
  tick_ms: 10
  active_window_ms: 30
  event_buffer_ms: 60
  map_without_track: track
  min_map_points: 300
  reinit_keep_pose: true
time_surface:
  mode: esvo2
  decay_ms: 20
  median_blur_kernel: 3
  tracking_blur_kernel: 5
  os_ts_blur_size: 7
adaptive_accumulation:
  cells_x: 8
  cells_y: 6
  convergence: 0.95
  check_every_events: 10
mapping:
  method: esvo2
  inv_depth_min: 0.16
  inv_depth_max: 1
  process_event_num: 3000
  event_window_ms: 10
  max_involved_events: 10000
  virtual_view_step_ms: 0.05
  denoising: false
  patch_width: 15
  patch_height: 7
  bm_min_disparity: 1
  bm_max_disparity: 40
  bm_step: 1
  bm_zncc_threshold: 0.1
  bm_subpixel: true
  bm_uniqueness: 0
  bm_lr_tolerance: -1
  residual_vis_threshold: 20
  stdvar_vis_threshold: 0.02
  age_vis_threshold: 1
  fusion_radius: 0
  fusion_strategy: const_points
  max_fusion_frames: 40
  max_fusion_points: 8000
  tdist_nu: 2.182
  tdist_scale: 17.277
  refine_iterations: 10
  smooth_time_surface: false
  regularization: true
  regularization_radius: 5
  regularization_min_neighbours: 8
  regularization_min_close: 8
  regularization_updates_map: true
  clean_after_sgm_leaves: true
  publish_min_points: 500
  sgm:
    num_disparities: 48
    block_size: 11
    p1: 968
    p2: 3872
    uniqueness_ratio: 11
    min_points: 500
    mask_window_ms: 2
    variance: 1e-06
  aa_process_event_num: 3000
  aa_cells_x: 8
  aa_cells_y: 6
  aa_sort_recency: false
  min_step_points: 100
  sampling_seed: 1
  eta_select_points: 0.1
  temporal_stereo: false
  temporal_min_distance_m: 0.04
  temporal_patch_rows: 5
  temporal_patch_cols: 31
  residual_vis_threshold_ln: 30
  stdvar_vis_threshold_ln: 1
  max_fusion_frames_ln: 40
  large_scale: false
tracking:
  max_registration_points: 4000
  batch_size: 300
  max_iterations: 10
  huber_threshold: 50
  solver: esvo_minibatch
  motion_prior: zero
  prior_max_extrapolation_ms: 0
  min_valid_fraction: 0.1
  min_points: 300
  border_px: 1
  resample_each_call: true
  second_order: true
  lm_ftol: 0.001
  lm_xtol: 0.001
  min_step_px: 0.01
trigger:
  policy: sean
  sean_scope: both
  fixed:
    track_every_ticks: 1
    map_every_ticks: 5
  event_count:
    track_events: 9300
    map_events: 46500
    max_idle_ticks: 0
  sean:
    network:
      cell_px: 32
      split_polarity: false
      input_gain: 0.1
      learn_input_gain: false
      tau: 2
      tau_li: 2
      v_threshold: 1
      v_reset: 0
      hidden: 128
      step_us: 1000
      head: paper
      activation: logistic
      surrogate_alpha: 4
      idle_input_ticks: 10
    learning:
      replay_capacity: 100
      batch_size: 32
      learn_start: 1
      train_every_ticks: 5
      learning_rate: 0.2
      grad_clip_norm: 10
      loss: huber
      huber_delta: 1
      discount: 0
      target_sync_steps: 10
      epsilon_start: 0.8
      epsilon_decay: 0.001
      epsilon_schedule: linear
      epsilon_min: 0.01
      epsilon_clock: network_step
      reward_scale: 4
      q_zero: -1
      off_counterfactual: true
    reward:
      normalize: true
      norm_rate: 0.01
      ne_norm_rate: 0.01
      alpha: 1
      lambda_e: 0.5
      gamma_map: 0.9
      gamma_track: 0.9
      r_idle_map: 3
      r_idle_track: 0.7
      idle_decay: per_tick
      lost_penalty: 0
    max_idle_ticks_map: 50
    max_idle_ticks_track: 5
