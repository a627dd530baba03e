# AA-THE-SEAN: ESVO2 w/o IMU with the mapping and tracking SEAN agents.
method: aa-the-sean
use_adaptive_accumulation: true
time_surface:
  mode: esvo2
mapping:
  method: esvo2
trigger:
  policy: sean
  sean_scope: both
