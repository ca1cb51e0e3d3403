# Tests of hvio::eval.
hvio_add_test(eval_tests
  SOURCES alignment_test.cpp cli_test.cpp compare_test.cpp evaluate_test.cpp geodetic_test.cpp
          metrics_test.cpp significance_test.cpp sweep_test.cpp
          trajectory_test.cpp
  DEPENDS hvio::eval)
target_include_directories(eval_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(eval_tests PRIVATE HVIO_EXECUTABLE="$<TARGET_FILE:hvio>"
  HVIO_PLOT_SCRIPT="${PROJECT_BINARY_DIR}/plot.py")
add_dependencies(eval_tests hvio)
