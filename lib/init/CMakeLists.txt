hvio_add_module(init
  SOURCES init_params.cpp geometry.cpp homography.cpp gyro_homography.cpp gyro_bias.cpp
    motion_field.cpp imu_scale.cpp homography_initializer.cpp pnp_initializer.cpp initializer.cpp
  DEPENDS hvio::frontend hvio::imu opencv_calib3d)
