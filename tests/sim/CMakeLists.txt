# Tests of hvio::sim.
hvio_add_test(test_sim
  SOURCES test_albedo_cache.cpp test_heightfield.cpp test_params.cpp test_render.cpp test_sensors.cpp test_trajectory.cpp
  DEPENDS hvio::sim)
hvio_add_test(test_simulate_cli SOURCES test_simulate_cli.cpp DEPENDS hvio::core)
target_compile_definitions(test_simulate_cli PRIVATE HVIO_EXE="$<TARGET_FILE:hvio>")
add_dependencies(test_simulate_cli hvio)
