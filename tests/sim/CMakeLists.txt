# Tests of hvio::sim.
hvio_add_test(test_sim
  SOURCES test_trajectory.cpp
  DEPENDS hvio::sim)
