add_executable(hvio main.cpp cmd_compare.cpp cmd_demo.cpp cmd_eval.cpp cmd_run.cpp cmd_simulate.cpp
                    progress.cpp)
target_include_directories(hvio PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(hvio PRIVATE hvio::io hvio::sim CLI11::CLI11 hvio_warnings)
set_target_properties(hvio PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
