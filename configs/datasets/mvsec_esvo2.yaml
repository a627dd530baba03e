# ESVO2 w/o IMU on MVSEC: what esvo2_core/cfg/tracking/tracking_upenn_AA.yaml changes (esvo.md 6.7).
# Applied after configs/datasets/mvsec.yaml for methods with mapping.method esvo2.
tracking:
  max_registration_points: 4000  # MAX_REGISTRATION_POINTS 4000 (ESVO: 2000)
