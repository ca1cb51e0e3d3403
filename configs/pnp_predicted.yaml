# Ablation: stereo PnP initialization (baseline) + the predicted pixel deviation
# (lib/backend/README.md), which separates that weighting's effect from the initializer's.
base: sim_downward.yaml
estimator:
  init:
    method: pnp
  pixel_deviation:
    mode: predicted
