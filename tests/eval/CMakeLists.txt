# Tests of hvio::eval.
hvio_add_test(test_eval
  SOURCES test_alignment.cpp test_cli.cpp test_compare.cpp test_evaluate.cpp test_geodetic.cpp
          test_html_report.cpp test_metrics.cpp test_significance.cpp test_sweep.cpp test_trajectory.cpp
  DEPENDS hvio::eval)
target_compile_definitions(test_eval PRIVATE HVIO_EXE="$<TARGET_FILE:hvio>"
  HVIO_PLOT_SCRIPT="${PROJECT_BINARY_DIR}/plot.py")
add_dependencies(test_eval hvio)
