# Modules in dependency order (DESIGN §1): core <- io <- frontend, imu <- init <- backend <-
# estimator; sim and eval depend on core/io only.
add_subdirectory(core)
add_subdirectory(io)
