# Ablation: homography initialization, fixed 1.5 px pixel deviation.
base: sim_downward.yaml
estimator:
  init:
    method: homography
  pixel_deviation:
    mode: fixed
    fixed_px: 1.5
