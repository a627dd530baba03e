# DSEC zurich_city_04 Prophesee Gen3.1 (640x480): dataset parameters shared by every method.
# Sources: esvo.md 6.4 (ESVO tracking_dsec.yaml), sean.md (replay 10 at 640x480).
tracking:
  max_registration_points: 2000  # MAX_REGISTRATION_POINTS
  batch_size: 300                # BATCH_SIZE
  max_iterations: 10             # MAX_ITERATION
  huber_threshold: 50.0
  min_points: 300
  # Deviation from ESVO / ESVO2 w/o IMU (zero-motion start): at street speed (~5 m/s, 5 cm and up to
  # ~1 deg per 10 ms tick) the mini-batch LM stops short of the optimum from a zero-motion start
  # and the shortfall accumulates as scale drift. Measured on the zurich_city_04b twin (esvo2,
  # 12.25 s): APE 226.5 cm zero-motion, 2.7 cm when every solve starts at the ground-truth pose
  # (--oracle track-init), 143 cm with ground-truth map poses but zero-motion starts (--oracle
  # map-poses), 37.1 cm with this prior (README, issue 6). `--set tracking.motion_prior=zero`
  # restores ESVO's behaviour.
  motion_prior: constant_velocity
  # Not capped (tracking.prior_max_extrapolation_ms 0): a cap of one tick helped THE-SEAN on the
  # DSEC tuning twins (results/sean/tune10) but made AA-THE-SEAN 3x worse on the full DSEC twins
  # (results/twins-r10), so it was reverted.
scheduler:
  min_map_points: 300
trigger:
  # Event-count baseline: mean left events per 10 ms tick of the dsec twins (zurich_city_04a twin:
  # 2.96 M ev/s left -> 30 k per tick); mapping 5x (20 Hz on average).
  event_count:
    track_events: 30000
    map_events: 150000
  sean:
    learning:
      replay_capacity: 10        # paper: 10 at 640x480
