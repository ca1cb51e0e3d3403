hvio_add_module(core
  SOURCES camera.cpp error.cpp lie.cpp time.cpp
  DEPENDS Eigen3::Eigen opencv_core)
