# Non-learning adaptive baseline (not in the paper): ESVO whose tracking and mapping trigger once
# enough events arrived since their last trigger (thresholds per dataset in configs/datasets/).
method: ts-event-count
use_adaptive_accumulation: false
time_surface:
  mode: esvo
mapping:
  method: esvo
trigger:
  policy: event_count
