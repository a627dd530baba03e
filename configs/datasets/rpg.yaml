# RPG stereo DAVIS240C (240x180): dataset parameters shared by every method (applied after
# configs/mapping/<esvo|esvo2>_rpg.yaml, before --config). Sources: esvo.md 6.4 (ESVO
# tracking_rpg.yaml), sean.md (replay 100 at <= 346x260).
tracking:
  max_registration_points: 2000  # MAX_REGISTRATION_POINTS
  batch_size: 300                # BATCH_SIZE
  max_iterations: 10             # MAX_ITERATION
  huber_threshold: 50.0          # huber_threshold
  min_points: 300                # BATCH_SIZE: a smaller reference means lost
scheduler:
  min_map_points: 300            # BATCH_SIZE (tracking refuses maps with fewer points)
trigger:
  # Event-count baseline (not in the paper): trigger after the mean number of left events per
  # 10 ms tick of the rpg twins (rpg_box twin: 1.42 M ev/s left -> 14 k per tick), so it triggers
  # on average at the fixed rates (100 Hz tracking, 20 Hz mapping) and redistributes them by event
  # rate. Real RPG recordings have fewer events; rescale with --set for real data.
  event_count:
    track_events: 14000
    map_events: 70000
  sean:
    learning:
      replay_capacity: 100       # paper: 100 at <= 346x260
