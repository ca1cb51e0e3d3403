# Tests of hvio::imu.
