# EuRoC MAV sequences (752x480 forward-looking stereo, no RTK, not planar): PnP initialization
# as VINS-Fusion, the paper's dynamic pixel deviation. EuRoC starts at rest on the ground.
base: sim_downward.yaml
estimator:
  frontend:
    max_features: 150
    min_distance_px: 30
  imu:
    static_duration_s: 1.0
  init:
    method: pnp
    start_height_m: 0.0
