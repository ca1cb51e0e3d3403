# Tests of hvio::estimator.
hvio_add_test(test_run SOURCES test_run.cpp DEPENDS hvio::estimator)
target_compile_definitions(test_run PRIVATE HVIO_EXE="$<TARGET_FILE:hvio>"
  HVIO_PROJECT_VERSION="${PROJECT_VERSION}")
add_dependencies(test_run hvio)
hvio_add_test(test_imu_only_phase SOURCES test_imu_only_phase.cpp DEPENDS hvio::estimator)
hvio_add_test(test_frontend_thread SOURCES test_frontend_thread.cpp DEPENDS hvio::estimator)
hvio_add_test(test_configs SOURCES test_configs.cpp DEPENDS hvio::estimator)
hvio_add_test(test_pipeline_sim SOURCES test_pipeline_sim.cpp
  DEPENDS hvio::estimator hvio::eval hvio::sim E2E SHARED_SUITES PipelineSim)
hvio_add_test(test_failure_detection SOURCES test_failure_detection.cpp DEPENDS hvio::estimator)
hvio_add_test(test_pipeline_recovery SOURCES test_pipeline_recovery.cpp
  DEPENDS hvio::estimator hvio::eval hvio::sim E2E SHARED_SUITES PipelineRecovery)
hvio_add_test(test_zero_velocity SOURCES test_zero_velocity.cpp DEPENDS hvio::estimator)
hvio_add_test(test_static_start SOURCES test_static_start.cpp
  DEPENDS hvio::estimator hvio::eval hvio::sim E2E SHARED_SUITES StaticStart)
