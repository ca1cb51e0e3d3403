# The paper's system: homography initialization + dynamic pixel deviation.
base: sim_downward.yaml
estimator:
  init:
    method: homography
  pixel_deviation:
    mode: dynamic
