hvio_add_module(init
  SOURCES init_params.cpp geometry.cpp homography.cpp
  DEPENDS hvio::frontend hvio::imu opencv_calib3d)
