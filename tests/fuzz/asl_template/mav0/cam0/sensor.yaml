%YAML:1.0
# Written by hvio.
sensor_type: camera
comment: "left camera"
T_BS:
  cols: 4
  rows: 4
  data: [-0.0139488914372, -0.999543940057, 0.02678320974, 0.06, 
         -0.998950838367, 0.0150991069967, 0.0432347024317, 0.05, 
         -0.0436193873653, -0.0261520336534, -0.998705872708, -0.08, 
         0, 0, 0, 1]
rate_hz: 20
resolution: [80, 50]
camera_model: pinhole
intrinsics: [50.2868919568, 50.2868919568, 39.825, 24.2625]  # fu, fv, cu, cv
distortion_model: radial-tangential
distortion_coefficients: [-0.12, 0.025, 0.0003, -0.0002]
