hvio_add_module(init
  SOURCES init_params.cpp
  DEPENDS hvio::frontend hvio::imu)
