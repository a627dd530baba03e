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
    # Safety rule (deviation, not in the paper): force a map after 50 idle decision ticks (500 ms).
    max_idle_ticks_map: 50
    # Deviations from the paper's state/learning rule: idle_input_ticks, idle_decay per_tick,
    # off_counterfactual; epsilon_clock network_step is a reading of "0.001 over every training
    # time-step" (the paper's 1 ms network time-step): exploration 0.8 -> 0.01 in 0.79 s.
    # History: results/sean/README.md section 5 (earlier constants, chosen on windows of reported twins).
    # Final (2026-12-15, results/sean/tune3): max_idle_ticks_map 50 and r_idle_track 0.8, chosen on
    # independent tuning twins (other scene seeds; MVSEC/DSEC trajectory segments outside every
    # evaluation window): TS-THE-SEAN vs esvo APE -17.3 %, TTR -24.8 %, MTR -26.9 % (6 twins, 2 seeds).
    network:
      idle_input_ticks: 10
      # Round 11 (results/sean/tune11) chose input_gain 0.1 on the tuning twins (APE -40.6 %, MTR
      # -61.4 % vs esvo); on the 12 full twins it gave APE -24.2 % vs the preset's -28.2 % (MVSEC 1/2
      # worse, 4 tracking losses), so the validation rule reverted it (results/twins-r11).
    learning:
      epsilon_clock: network_step
      off_counterfactual: true
    reward:
      r_idle_map: 2.0
      r_idle_track: 0.8
      idle_decay: per_tick
