# DSEC zurich_city_04 Prophesee Gen3.1 (640x480): dataset parameters shared by every method.
# Sources: esvo.md 6.4 (ESVO tracking_dsec.yaml), sean.md (replay 10 at 640x480).
tracking:
  max_registration_points: 2000  # MAX_REGISTRATION_POINTS
  batch_size: 300                # BATCH_SIZE
  max_iterations: 10             # MAX_ITERATION
  huber_threshold: 50.0
  min_points: 300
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
