# Google Benchmark programs: speed targets are measured and reported here, never asserted in
# unit tests.
# hvio_add_benchmark(<name> SOURCES ... DEPENDS ...)
function(hvio_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPENDS} benchmark::benchmark hvio_warnings)
endfunction()
hvio_add_benchmark(bench_render SOURCES bench_render.cpp DEPENDS hvio::sim)
hvio_add_benchmark(bench_frontend SOURCES bench_frontend.cpp DEPENDS hvio::frontend)
target_include_directories(bench_frontend PRIVATE ${PROJECT_SOURCE_DIR}/tests)
hvio_add_benchmark(bench_backend SOURCES bench_backend.cpp DEPENDS hvio::backend hvio::sim)
target_include_directories(bench_backend PRIVATE ${PROJECT_SOURCE_DIR}/tests)
