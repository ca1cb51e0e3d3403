# Ablation: PnP initialization, dynamic pixel deviation.
base: sim_downward.yaml
estimator:
  init:
    method: pnp
  pixel_deviation:
    mode: dynamic
