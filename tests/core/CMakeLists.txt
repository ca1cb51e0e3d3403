hvio_add_test(test_core SOURCES test_camera.cpp test_lie.cpp DEPENDS hvio::core)
