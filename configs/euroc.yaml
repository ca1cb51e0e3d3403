# EuRoC MAV sequences (752x480 forward-looking stereo, no RTK, not planar): PnP initialization
# as VINS-Fusion, the paper's dynamic pixel deviation. EuRoC starts at rest on the ground: the
# initialization starts at once on the first frames, as VINS-Fusion's, and still frames hold the
# position (lib/estimator/README.md, Static start). Every other key is the base's.
base: sim_downward.yaml
estimator:
  init:
    method: pnp
    start_height_m: 0.0
    window_fill: every_frame
  zero_velocity:
    enabled: true
