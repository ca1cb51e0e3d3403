# Default estimator config: the simulated downward-looking stereo MAV (configs/sim/*), paper
# system (homography initialization + dynamic pixel deviation). Every key is optional; these
# are the defaults, listed so that they can be seen and overridden with --set.
estimator:
  frontend:
    max_features: 150
    min_distance_px: 30
    quality_level: 0.01
    klt_window_px: 21
    klt_pyramid_levels: 3
    klt_max_iterations: 30
    forward_backward_px: 0.5
    ransac_threshold_px: 1.0
    ransac_confidence: 0.99
    stereo_epipolar_px: 2.0
    stereo_min_depth_m: 0.1
    stereo_max_depth_m: 100.0
    stereo_seed: infinity
    stereo_equalize_gain: false
    keyframe_parallax_px: 10.0
    keyframe_min_tracks: 20
    coverage_grid_cols: 8
    coverage_grid_rows: 5
  imu:
    gravity_mps2: 9.81
    repropagate_gyro_bias_radps: 0.01
    repropagate_accel_bias_mps2: 0.1
    static_duration_s: 1.0
    static_max_gyro_std_radps: 0.02
    static_max_accel_std_mps2: 0.2
  init:
    method: homography
    start_height_m: 1.0
    window_fill: keyframes
    min_features: 30
    min_pnp_points: 10
    homography_ransac_px: 1.0
    pnp_ransac_px: 2.0
    max_scale_deviation: 0.5
    scale_source: eq8
    min_plane_points: 5
    imu_scale_fallback: false
    max_imu_scale_sigma: 0.05
    gyro_bias: visual
    visual_rotation_sigma_rad: 0.01
    homography_rotation: decomposition
    fix_prior_normal: false
    velocity_huber_px_per_s: 5.0
    min_velocity_features: 10
    velocity_fusion: replace
  pixel_deviation:
    mode: dynamic
    fixed_px: 1.5
    tracker_px: 0.5
    huber_px: 1.5
  backend:
    window_size: 10
    max_iterations: 8
    huber_sigmas: 1.0
    min_track_frames: 2
    min_depth_m: 0.1
    max_depth_m: 100.0
    min_triangulation_angle_deg: 1.0
    min_sigma_px: 0.5
    max_sigma_px: 10.0
    outlier_px: 4.5
    feature_outlier_px: 3.0
    gauge_sigma_m: 0.001
    gauge_sigma_rad: 0.001
    prior_gyro_bias_radps: 0.01
    prior_accel_bias_mps2: 0.1
    num_threads: 1
  # Failure detection in the VIO phase (VINS-Fusion's failureDetection()): a failed back-end step
  # drops the back end and re-initializes from IMU dead reckoning (lib/estimator/README.md).
  failure:
    enabled: true                # false: never check, never reset
    min_tracked_features: 10     # a frame whose solve has fewer features with a depth is lost
    max_accel_bias_mps2: 2.5     # accelerometer bias norm beyond any MEMS IMU's (VINS-Fusion)
    max_gyro_bias_radps: 1.0     # gyroscope bias norm limit (VINS-Fusion)
    max_position_jump_m: 5.0     # position change between consecutive frames (VINS-Fusion)
    max_speed_mps: 15.0          # speed no micro air vehicle reaches
    lost_frames: 0               # lost frames before a reset; 0: never for that alone (README)
    reinit_method: pnp           # initializer after a reset: pnp|homography|same (init.method);
                                 # pnp: the homography needs translation, a hover has none (README)
  # Zero-velocity detection (ZUPT): still when the IMU's spread over window_s is within
  # imu.static_max_* and the tracks' median image speed below max_flow_px_per_s; then the IMU-only state holds its position at zero
  # velocity and the back end adds a zero-velocity factor (lib/estimator/README.md, Static start).
  zero_velocity:
    enabled: false
    window_s: 0.25
    max_flow_px_per_s: 5.0
    min_tracks: 10
    sigma_mps: 0.01
    position_sigma_m: 0.001
