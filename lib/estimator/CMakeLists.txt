hvio_add_module(estimator
  SOURCES estimator_params.cpp failure_detection.cpp frontend_thread.cpp imu_only_phase.cpp
    pipeline.cpp run.cpp run_outputs.cpp zero_velocity.cpp
  DEPENDS hvio::backend hvio::frontend hvio::imu hvio::init)
