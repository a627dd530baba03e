# MVSEC indoor_flying DAVIS346 (346x260): dataset parameters shared by every method. Sources:
# esvo.md 6.4 (ESVO tracking_upenn.yaml), sean.md (replay 100 at 346x260).
tracking:
  max_registration_points: 2000  # MAX_REGISTRATION_POINTS
  batch_size: 300                # BATCH_SIZE
  max_iterations: 10             # MAX_ITERATION
  huber_threshold: 50.0
  min_points: 300
scheduler:
  min_map_points: 300
trigger:
  # Event-count baseline: mean left events per 10 ms tick of the mvsec twins (indoor_flying1 twin:
  # 0.93 M ev/s left -> 9.3 k per tick); mapping 5x (20 Hz on average).
  event_count:
    track_events: 9300
    map_events: 46500
  sean:
    learning:
      replay_capacity: 100       # paper: 100 at 346x260
