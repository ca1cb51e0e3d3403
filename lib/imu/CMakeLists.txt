hvio_add_module(imu
  SOURCES imu_buffer.cpp imu_factor.cpp imu_params.cpp pose_manifold.cpp preintegration.cpp propagation.cpp
          static_alignment.cpp
  DEPENDS hvio::io Ceres::ceres)
