# The VINS-Fusion-like baseline with VINS-Fusion's start: the PnP initializer on the first frames
# (no height to climb, every frame fills the window), and still frames held at zero velocity
# (lib/estimator/README.md, Static start). For recordings that start standing with the ground in
# stereo view; on the take-offs from the ground (cameras 10 cm up) it waits for stereo anyway.
base: baseline.yaml
estimator:
  init:
    start_height_m: 0.0
    window_fill: every_frame
  zero_velocity:
    enabled: true
