# Oblique take-off (paper IV.B, Fig. 7a): 3 s at rest, then a climb at about 35 degrees with
# forward speed while the cameras are still close to the ground, hover at 8 m.
seed: 1
scene: helipad
duration_s: 0  # whole trajectory (22 s)
trajectory:
  # [t_s, east_m, north_m, up_m, yaw_deg]; climb slope 0.7 (35 deg) along east.
  waypoints: [0.0, 0.0, 0.0, 0.18, 0.0,
              3.0, 0.0, 0.0, 0.18, 0.0,
              5.0, 1.5, 0.0, 1.23, 0.0,
              8.0, 5.0, 0.0, 3.68, 0.0,
              11.0, 8.5, 0.0, 6.13, 0.0,
              13.5, 11.0, 0.0, 7.88, 0.0,
              22.0, 11.0, 0.0, 7.88, 0.0]
