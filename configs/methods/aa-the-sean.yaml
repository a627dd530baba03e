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
    # Settings the paper leaves open, chosen on tuning twins (/work/tw/sean_rpg_desk_10s,
    # sean_rpg_box_10s = the first 10 s of the reported rpg_desk / rpg_box twins, sean_rpg_monitor_s7,
    # sean_mvsec_indoor_flying2_4s; results/sean/README.md section 5). Deviations from the paper's state/learning rule: idle_input_ticks, idle_decay
    # per_tick, off_counterfactual; epsilon_clock network_step is a reading of "0.001 over every
    # training time-step" (the paper's 1 ms network time-step): exploration 0.8 -> 0.01 in 0.79 s.
    # r_idle_map 2.0 / r_idle_track 0.6 (was 1.8 / 0.6): on the 4 tuning twins (rpg desk/box 10 s,
    # rpg_monitor_s7, mvsec_indoor_flying2_4s; seeds 1, 2) TS-THE-SEAN vs esvo APE +7 %, TTR -17 %,
    # MTR -25 %, AA-THE-SEAN vs esvo2 APE +22 %, TTR -11 %, MTR -36 %. r_idle_map 2.4 / 0.8 was
    # better on the RPG twins but stops mapping on MVSEC (APE +290 % on mvsec_indoor_flying2_4s).
    network:
      idle_input_ticks: 10
    learning:
      epsilon_clock: network_step
      off_counterfactual: true
    reward:
      r_idle_map: 2.0
      r_idle_track: 0.6
      idle_decay: per_tick
