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
  sean:
    # Reward constants the paper leaves open, chosen on the tuning twins rpg_desk and
    # mvsec_indoor_flying2 (4 s, seed 1; results/sean/README.md): of r_idle_map/r_idle_track
    # 1.1/0.6 (library default), 1.5/0.8, 2.0/1.0, 2.5/1.2, the last gave the lowest MTR, TTR and
    # APE on both.
    reward:
      r_idle_map: 2.5
      r_idle_track: 1.2
