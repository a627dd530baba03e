# Non-learning adaptive baseline (not in the paper) on ESVO2 w/o IMU.
method: aa-event-count
use_adaptive_accumulation: true
time_surface:
  mode: esvo2
mapping:
  method: esvo2
trigger:
  policy: event_count
