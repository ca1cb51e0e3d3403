# A static start (hvio issue 20): 5 s standing still, then a vertical take-off to 6 m and a hover.
# The rig stands on a take-off stand with its cameras 1.1 m above the ground: standing on the
# ground (10 cm) a 10 cm stereo baseline sees no common ground (disparity over half the image),
# so no stereo initializer can start there. The motors spin up 1 s before lift-off (vibration).
# Keys, units and defaults: lib/sim/README.md.
seed: 1
scene: asphalt
duration_s: 0  # 0: the whole trajectory (20 s)
trajectory:
  # Body (IMU) waypoints: [t_s, east_m, north_m, up_m, yaw_deg]; the cameras are 8 cm below.
  waypoints: [0.0, 0.0, 0.0, 1.18, 20.0,
              5.0, 0.0, 0.0, 1.18, 20.0,
              7.0, 0.0, 0.0, 1.8, 20.0,
              11.0, 0.1, 0.05, 6.0, 25.0,
              20.0, 0.1, 0.05, 6.0, 25.0]
