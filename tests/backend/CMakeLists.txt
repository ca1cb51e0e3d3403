# Tests of hvio::backend.
hvio_add_test(test_backend_factors SOURCES test_factors.cpp DEPENDS hvio::backend)
hvio_add_test(test_pixel_deviation SOURCES test_pixel_deviation.cpp DEPENDS hvio::backend)
hvio_add_test(test_marginalization SOURCES test_marginalization.cpp DEPENDS hvio::backend)
hvio_add_test(test_sliding_window SOURCES test_sliding_window.cpp DEPENDS hvio::backend)
hvio_add_test(test_backend_params SOURCES test_backend_params.cpp DEPENDS hvio::backend)
hvio_add_test(test_backend_sim SOURCES test_backend_sim.cpp DEPENDS hvio::backend hvio::sim E2E)
