include(GoogleTest)

# hvio_add_test(<name> SOURCES ... DEPENDS ... [E2E] [TIMEOUT s] [SHARED_SUITES suite ...])
# One GoogleTest executable. Its cases are labelled `unit` (no simulated flight, the quick set:
# `ctest -L unit`) or, with E2E, `e2e`; each has a timeout (default 60 s, 600 s for E2E) so a
# hang fails instead of stalling the run. Every case is its own ctest test, except the cases of
# SHARED_SUITES: suites that simulate a flight and run the estimator once in SetUpTestSuite and
# share the outcome between their cases. Each of those is one ctest test (`Suite.*`) in one
# process, so the flight is made once per suite, not once per case. Tests run with the source
# tree's root as working directory.
function(hvio_add_test name)
  cmake_parse_arguments(ARG "E2E" "TIMEOUT" "SOURCES;DEPENDS;SHARED_SUITES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(${name} PRIVATE ${ARG_DEPENDS} GTest::gtest GTest::gtest_main hvio_warnings)
  set(label unit)
  set(timeout 60)
  if(ARG_E2E)
    set(label e2e)
    set(timeout 600)
  endif()
  if(ARG_TIMEOUT)
    set(timeout ${ARG_TIMEOUT})
  endif()
  set(filter "*")
  if(ARG_SHARED_SUITES)
    list(TRANSFORM ARG_SHARED_SUITES APPEND ".*" OUTPUT_VARIABLE shared)
    list(JOIN shared ":" shared)
    set(filter "-${shared}")
  endif()
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60
    TEST_FILTER "${filter}" PROPERTIES LABELS ${label} TIMEOUT ${timeout})
  foreach(suite IN LISTS ARG_SHARED_SUITES)
    add_test(NAME ${suite}.* COMMAND ${name} --gtest_filter=${suite}.*
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(${suite}.* PROPERTIES LABELS ${label} TIMEOUT ${timeout})
  endforeach()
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
