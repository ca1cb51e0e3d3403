# Vertical take-off (paper IV.B, Fig. 7b): 3 s at rest on the ground with the cameras 10 cm
# above it, a vertical climb to 6 m, hover. Keys, units and defaults: lib/sim/README.md.
seed: 1
scene: helipad
duration_s: 0  # 0: the whole trajectory (20 s); longer holds the last waypoint
trajectory:
  # Body (IMU) waypoints: [t_s, east_m, north_m, up_m, yaw_deg], up above the ground the rig
  # stands on. The cameras sit 8 cm below the IMU, so up 0.18 puts them 10 cm above ground.
  waypoints: [0.0, 0.0, 0.0, 0.18, 20.0,
              3.0, 0.0, 0.0, 0.18, 20.0,
              5.0, 0.0, 0.0, 0.8, 20.0,
              9.0, 0.1, 0.05, 6.0, 25.0,
              20.0, 0.1, 0.05, 6.0, 25.0]
