# ESVO2 w/o IMU on RPG: what esvo2_core/cfg/tracking/tracking_rpg_AA.yaml changes (esvo.md 6.7).
# Applied after configs/datasets/rpg.yaml for methods with mapping.method esvo2.
tracking:
  max_iterations: 20             # MAX_ITERATION 20 (ESVO: 10)
