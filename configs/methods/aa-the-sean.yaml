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
    # Safety rule (deviation, not in the paper): force a map after 50 idle decision ticks (500 ms).
    max_idle_ticks_map: 50
    # Deviations from the paper's state/learning rule: idle_input_ticks, idle_decay per_tick,
    # off_counterfactual; epsilon_clock network_step is a reading of "0.001 over every training
    # time-step" (the paper's 1 ms network time-step): exploration 0.8 -> 0.01 in 0.79 s.
    # History: results/sean/README.md section 5 (earlier constants, chosen on windows of reported twins).
    # Final (2026-12-15, results/sean/tune3): max_idle_ticks_map 50 and r_idle_map 3.0, chosen on
    # independent tuning twins (other scene seeds; MVSEC/DSEC trajectory segments outside every
    # evaluation window): AA-THE-SEAN vs esvo2 APE -0.4 %, TTR -16.5 %, MTR -73.1 % (6 twins, 2 seeds);
    # 27.5 % of the maps there are forced by the max-idle rule.
    # Round 4 (2026-12-15, results/sean/tune4, same tuning twins, rule fixed before the runs):
    # cell_px 32 (4x fewer LI inputs, SEAN 2.2-2.4x cheaper per tick): tuning APE -2.1 %, TTR -11.8 %,
    # MTR -73.2 % vs esvo2 (cell 16: -0.4 / -16.5 / -73.1 %).
    # Round 5 (2026-12-15, results/sean/tune5, same tuning twins, rule fixed before the runs, TTR
    # counted after exploration): r_idle_track 0.7 (was 0.6): tuning APE -5.3 %, TTR -16.2 %
    # (ticks >= 1 s: -14.1 %), MTR -73.2 % vs esvo2.
    # Round 6 (2026-12-15, results/sean/tune6, 4 seeds, rule fixed before the runs): r_idle_track
    # 0.9 with the tracking safety cap max_idle_ticks_track 5 (deviation: force a track after 5 idle
    # ticks = 50 ms): tuning APE +21.0 %, TTR after 1 s -26.5 %, MTR -74.7 % vs esvo2 (the round-5
    # preset: +22.6 / -14.8 / -74.7 % with 4 seeds).
    # Round 12 (2026-12-15, results/sean/tune12, 4 seeds, rule fixed before the runs): input_gain 0.1
    # (graded input: a 32 px cell fires at a rate that grows with its event count, instead of at
    # every step it has an event) with r_idle_track 0.7: tuning APE +4.7 %, TTR -21.1 %, MTR -71.9 %
    # vs esvo2, 1 twin worse by > 10 % (round 6 preset: +21.0 / -27.8 / -74.7 %, 3 twins).
    max_idle_ticks_track: 5
    network:
      idle_input_ticks: 10
      cell_px: 32
      input_gain: 0.1
    learning:
      epsilon_clock: network_step
      off_counterfactual: true
    reward:
      r_idle_map: 3.0
      r_idle_track: 0.7
      idle_decay: per_tick
