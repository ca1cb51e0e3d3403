hvio_add_module(core
  SOURCES camera.cpp error.cpp lie.cpp time.cpp
  DEPENDS Eigen3::Eigen opencv_core)
# core/version.h: the version of project(VERSION), the one place it is written.
configure_file(version.h.in ${PROJECT_BINARY_DIR}/generated/core/version.h @ONLY)
target_include_directories(hvio_core PUBLIC ${PROJECT_BINARY_DIR}/generated)
