# The paper's system with hvio's corrections, each a key of its own: of its initializer
# (lib/init/README.md has the reasons and the measured effect), the rotation between keyframes
# from the gyro, H - R = (t / d) n^T fitted for the translation and the normal; of its
# weighting (lib/backend/README.md), the predicted pixel deviation.
base: paper.yaml
estimator:
  init:
    homography_rotation: gyro
  pixel_deviation:
    mode: predicted
