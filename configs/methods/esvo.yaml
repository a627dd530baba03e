# ESVO (Zhou et al., T-RO 2021): time-surface mapping and tracking at fixed rates
# (tracking every 10 ms tick = 100 Hz, mapping every 5th tick = 20 Hz).
method: esvo
use_adaptive_accumulation: false
time_surface:
  mode: esvo
mapping:
  method: esvo
trigger:
  policy: fixed
