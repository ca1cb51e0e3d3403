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
  # Failure detection: the simulated MAV's limits hold for EuRoC too (the MAV flies below
  # 2.5 m/s).
  failure:
    enabled: true                # false: never check, never reset
    min_tracked_features: 10     # a frame whose solve has fewer features with a depth is lost
    max_accel_bias_mps2: 2.5     # accelerometer bias norm limit (VINS-Fusion)
    max_gyro_bias_radps: 1.0     # gyroscope bias norm limit (VINS-Fusion)
    max_position_jump_m: 5.0     # position change between consecutive frames (VINS-Fusion)
    max_speed_mps: 15.0          # speed limit
    lost_frames: 0               # lost frames before a reset; 0: never for that alone
    reinit_method: pnp           # initializer after a reset: pnp|homography|same (init.method)
