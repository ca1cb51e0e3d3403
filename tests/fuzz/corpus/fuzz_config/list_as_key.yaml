# A static start (hvio issue 20stands on 2.5a toy (20 s)
trajectory:
  # Body (IMU) waypoints: [t_s, eats_m, nor  5.0, 0.0, 0.0, 1.18, 25, 6.0, 25.0,
              and a hover.
# The rig stands on a tory (20 s)
trajectory:
  # Body (IMU) waypoints: [t_s, eats_m, north_m, up_m, yaw_deg]; the cameras ar 2.5a toy (20 s)
trajectory:
  ? Body (IMU) waypoints: [t_s, eats_m, nor  5.0, 0.0, 0.0, 1.18, 25, 6.0, 25.00,
              20.0, 0.1, 0.05, 6.0, 25.0]
