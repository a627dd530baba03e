# ESVO2 without IMU (Niu et al., T-RO 2025): adaptive-accumulation contour sampling and fast block
# matching for mapping, TS registration for tracking, fixed rates (100 Hz / 20 Hz, as the paper's
# Table II shows for this baseline).
method: esvo2
use_adaptive_accumulation: true
time_surface:
  mode: esvo2
mapping:
  method: esvo2
trigger:
  policy: fixed
