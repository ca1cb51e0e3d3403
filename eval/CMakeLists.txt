# hvio::eval (DESIGN §1, §7): RTK -> local ENU/NED, association, alignment, metrics, reports,
# plots (eval/plot.py) and the config comparison. Depends on core/io only.
add_library(hvio_eval
  alignment.cpp compare.cpp compare_plan.cpp compare_report.cpp compare_table.cpp compare_tex.cpp evaluate.cpp geodetic.cpp html_report.cpp metrics.cpp plots.cpp
  process.cpp report.cpp run_info.cpp significance.cpp sweep.cpp trajectory.cpp)
add_library(hvio::eval ALIAS hvio_eval)
target_include_directories(hvio_eval PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(hvio_eval SYSTEM PUBLIC ${GeographicLib_INCLUDE_DIRS})
target_link_libraries(hvio_eval PUBLIC hvio::io ${GeographicLib_LIBRARIES} PRIVATE hvio_warnings)
# The plot script lies beside the hvio executable (eval/plots.h findPlotScript), in the build tree
# as once installed, so that either can move.
configure_file(plot.py ${PROJECT_BINARY_DIR}/plot.py COPYONLY)
install(PROGRAMS plot.py DESTINATION share/hvio)
