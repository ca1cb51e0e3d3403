# Tests of hvio::init.
hvio_add_test(test_homography SOURCES test_homography.cpp DEPENDS hvio::init hvio::sim)
hvio_add_test(test_initializer SOURCES test_initializer.cpp DEPENDS hvio::init hvio::sim)
hvio_add_test(test_init_params SOURCES test_init_params.cpp DEPENDS hvio::init)
hvio_add_test(test_init_sim SOURCES test_init_sim.cpp DEPENDS hvio::init hvio::sim E2E)
