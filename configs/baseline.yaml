# VINS-Fusion-like baseline: stereo PnP initialization + fixed 1.5 px pixel deviation.
base: sim_downward.yaml
estimator:
  init:
    method: pnp
  pixel_deviation:
    mode: fixed
    fixed_px: 1.5
