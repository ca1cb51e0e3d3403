# hvio::sim (DESIGN §1): trajectories, IMU/RTK models, procedural scenes, ray-cast renderer.
hvio_add_module(sim
  SOURCES albedo_cache.cpp heightfield.cpp renderer.cpp scene.cpp sensor_models.cpp simulate.cpp texture.cpp trajectory.cpp
  DEPENDS hvio::io opencv_imgproc ${GeographicLib_LIBRARIES})
target_include_directories(hvio_sim SYSTEM PUBLIC ${GeographicLib_INCLUDE_DIRS})
# The AVX2 lanes reproduce the scalar arithmetic bit for bit (sim/texture_avx2.h): no fused
# multiply-adds on either side if a build adds -march, also in the inline sampling of
# sim/texture.h compiled by the targets that use the library.
target_compile_options(hvio_sim PUBLIC -ffp-contract=off)
