# EuRoC MAV sequences (752x480 forward-looking stereo, no RTK, not planar): PnP initialization
# as VINS-Fusion, the paper's dynamic pixel deviation. EuRoC starts at rest on the ground, so
# initialization starts at once. Every other key is the base's.
base: sim_downward.yaml
estimator:
  init:
    method: pnp
    start_height_m: 0.0
