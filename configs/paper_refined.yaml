# The paper's system with hvio's corrections, each a key of its own: of its initializer
# (lib/init/README.md has the reasons and the measured effect), the rotation between keyframes
# from the gyro, H - R = (t / d) n^T fitted for the translation and the normal, the scale from
# the stereo points' plane distances (no PnP) with the IMU alignment's where they are too few,
# and the motion-field velocity fused with the IMU-only one by their covariances; of its front
# end (lib/estimator/README.md), the right image's gain equalized before stereo matching; of its
# weighting (lib/backend/README.md), the predicted pixel deviation.
base: paper.yaml
estimator:
  frontend:
    stereo_equalize_gain: true
  init:
    homography_rotation: gyro
    scale_source: plane
    imu_scale_fallback: true
    velocity_fusion: covariance
  pixel_deviation:
    mode: predicted
