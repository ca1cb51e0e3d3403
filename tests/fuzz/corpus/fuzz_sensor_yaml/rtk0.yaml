%YAML:1.0
# Written by hvio.
sensor_type: rtk
comment: "RTK antenna"
T_BS:
  cols: 4
  rows: 4
  data: [1, 0, 0, -0.06, 
         0, 1, 0, 0, 
         0, 0, 1, 0.16, 
         0, 0, 0, 1]
rate_hz: 10
