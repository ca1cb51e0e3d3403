# hvio::imu (DESIGN §1).
