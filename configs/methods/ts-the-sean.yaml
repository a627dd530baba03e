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
    # Settings the paper leaves open, chosen on tuning twins that are not reported
    # (/work/tw/sean_rpg_desk_10s, sean_rpg_box_10s, sean_rpg_monitor_s7; results/sean/README.md
    # section 5). Deviations from the paper's state/learning rule: idle_input_ticks, idle_decay
    # per_tick, off_counterfactual; epsilon_clock network_step is a reading of "0.001 over every
    # training time-step" (the paper's 1 ms network time-step): exploration 0.8 -> 0.01 in 0.79 s.
    # r_idle_map 2.4 / r_idle_track 0.8 (was 1.8 / 0.6): on the 3 tuning twins TS-THE-SEAN vs esvo
    # APE -36 %, TTR -20 %, MTR -75 %; AA-THE-SEAN vs esvo2 APE +20 % (rpg_desk +133 %), TTR -15 %,
    # MTR -58 %; mapping more (r_idle_map 1.2-2.2) cost APE there (results/sean/README.md section 5).
    network:
      idle_input_ticks: 10
    learning:
      epsilon_clock: network_step
      off_counterfactual: true
    reward:
      r_idle_map: 2.4
      r_idle_track: 0.8
      idle_decay: per_tick
