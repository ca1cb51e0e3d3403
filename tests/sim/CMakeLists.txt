# Tests of hvio::sim.
