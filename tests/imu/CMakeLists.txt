# Tests of hvio::imu.
hvio_add_test(test_preintegration SOURCES test_preintegration.cpp DEPENDS hvio::imu)
hvio_add_test(test_imu_buffer SOURCES test_imu_buffer.cpp DEPENDS hvio::imu)
hvio_add_test(test_imu_factor SOURCES test_imu_factor.cpp DEPENDS hvio::imu)
hvio_add_test(test_propagation SOURCES test_propagation.cpp DEPENDS hvio::imu)
hvio_add_test(test_imu_sim SOURCES test_imu_sim.cpp DEPENDS hvio::imu hvio::sim)
