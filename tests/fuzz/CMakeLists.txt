# libFuzzer targets (HVIO_FUZZ=ON, clang): tests/fuzz/README.md.
foreach(target fuzz_asl_csv fuzz_sensor_yaml fuzz_config fuzz_tum fuzz_nmea)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE hvio::estimator hvio::eval hvio::sim hvio_warnings)
  target_compile_definitions(${target} PRIVATE
    HVIO_FUZZ_TEMPLATE="${CMAKE_CURRENT_SOURCE_DIR}/asl_template")
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  list(APPEND fuzz_targets ${target})
endforeach()
add_custom_target(fuzz_targets DEPENDS ${fuzz_targets})
