# The paper's system with hvio's corrections of its initializer (issue 16), each a key of its own
# (lib/init/README.md has the reasons and the measured effect): the rotation between keyframes
# from the gyro, H - R = (t / d) n^T fitted for the translation and the normal.
base: paper.yaml
estimator:
  init:
    homography_rotation: gyro
