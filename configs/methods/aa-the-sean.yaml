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
  sean:
    # Settings the paper leaves open, chosen on tuning twins (not the reported ones;
    # results/sean/README.md): on rpg_desk 10 s (seed 1) r_idle_map 1.8 / r_idle_track 0.6 with the
    # per-tick idle decay gamma^k and the idle input in the state gave the lowest APE with TTR
    # 96 % / MTR 10 % after exploration; the paper-as-written stationary OFF reward (idle_decay
    # once, no idle input) either maps on ~half the ticks (1.1/0.6) or stops mapping and tracking
    # (2.5/1.2: tracking on 10 % of the ticks after exploration). Deviations from the
    # paper's state and reward: idle_input_ticks, idle_decay per_tick.
    network:
      idle_input_ticks: 10
    reward:
      r_idle_map: 1.8
      r_idle_track: 0.6
      idle_decay: per_tick
