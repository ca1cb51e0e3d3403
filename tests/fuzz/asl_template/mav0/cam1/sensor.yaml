%YAML:1.0
# Written by hvio.
sensor_type: camera
comment: "right camera"
T_BS:
  cols: 4
  rows: 4
  data: [-0.0173676879671, -0.999440812453, 0.028573166049, 0.0586051108563, 
         -0.998775435493, 0.0186659985425, 0.0458171360313, -0.0498950838367, 
         -0.0463248623352, -0.0277424386419, -0.998541117945, -0.0843619387365, 
         0, 0, 0, 1]
rate_hz: 20
resolution: [80, 50]
camera_model: pinhole
intrinsics: [50.2868919568, 50.2868919568, 39.2875, 24.7875]  # fu, fv, cu, cv
distortion_model: radial-tangential
distortion_coefficients: [-0.12, 0.025, 0.0003, -0.0002]
