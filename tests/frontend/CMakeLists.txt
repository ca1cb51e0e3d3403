# Tests of hvio::frontend.
hvio_add_test(test_feature_tracker SOURCES test_feature_tracker.cpp DEPENDS hvio::frontend)
hvio_add_test(test_frontend_sim SOURCES test_frontend_sim.cpp DEPENDS hvio::frontend hvio::sim E2E)
