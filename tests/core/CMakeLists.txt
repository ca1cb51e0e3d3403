hvio_add_test(test_core SOURCES test_camera.cpp test_lie.cpp test_statistics.cpp test_time.cpp
              DEPENDS hvio::core)
