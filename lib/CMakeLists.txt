# Modules in dependency order (DESIGN §1): core <- io <- frontend, imu <- init <- backend <-
# estimator; sim and eval depend on core/io only.
add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(frontend)
add_subdirectory(imu)
add_subdirectory(init)
add_subdirectory(backend)
add_subdirectory(estimator)
add_subdirectory(sim)
