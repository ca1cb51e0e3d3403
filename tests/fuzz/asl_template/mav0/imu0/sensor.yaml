%YAML:1.0
# Written by hvio.
sensor_type: imu
comment: "IMU"
T_BS:
  cols: 4
  rows: 4
  data: [1, 0, 0, 0, 
         0, 1, 0, 0, 
         0, 0, 1, 0, 
         0, 0, 0, 1]
rate_hz: 200
gyroscope_noise_density: 0.00026
gyroscope_random_walk: 4e-05
accelerometer_noise_density: 0.0022
accelerometer_random_walk: 0.001
