include(GoogleTest)

# hvio_add_test(<name> SOURCES ... DEPENDS ...): one GoogleTest executable, every test case
# registered with ctest. Tests run with the source tree's root as working directory.
function(hvio_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(${name} PRIVATE ${ARG_DEPENDS} GTest::gtest GTest::gtest_main hvio_warnings)
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(frontend)
add_subdirectory(imu)
add_subdirectory(estimator)
add_subdirectory(sim)
add_subdirectory(eval)
add_subdirectory(app)
add_subdirectory(init)
add_subdirectory(backend)
