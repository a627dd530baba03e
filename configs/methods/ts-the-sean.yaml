# TS-THE-SEAN: ESVO with the mapping and tracking SEAN agents deciding at every 10 ms tick.
method: ts-the-sean
use_adaptive_accumulation: false
time_surface:
  mode: esvo
mapping:
  method: esvo
trigger:
  policy: sean
  sean_scope: both
