# Tests of hvio::init.
hvio_add_test(test_homography SOURCES test_homography.cpp DEPENDS hvio::init hvio::sim)
