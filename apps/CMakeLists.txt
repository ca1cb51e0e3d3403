# Configs embedded into the binary for `hvio demo` (re-generated when one of them changes).
set(HVIO_EMBEDDED_CONFIGS sim_downward.yaml paper.yaml baseline.yaml sim/vertical_takeoff.yaml)
set(HVIO_EMBEDDED_ENTRIES "")
foreach(config ${HVIO_EMBEDDED_CONFIGS})
  set(path ${PROJECT_SOURCE_DIR}/configs/${config})
  file(READ ${path} content)
  string(APPEND HVIO_EMBEDDED_ENTRIES "    {\"${config}\", R\"hvio_config(${content})hvio_config\"},\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${path})
endforeach()
configure_file(embedded_configs.h.in ${PROJECT_BINARY_DIR}/generated/apps/embedded_configs.h @ONLY)

add_executable(hvio main.cpp cmd_compare.cpp cmd_demo.cpp cmd_eval.cpp cmd_import.cpp cmd_run.cpp
                    cmd_simulate.cpp progress.cpp)
target_include_directories(hvio PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(hvio PRIVATE hvio::io hvio::estimator hvio::sim hvio::eval CLI11::CLI11
                                   hvio_warnings)
set_target_properties(hvio PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
install(TARGETS hvio RUNTIME DESTINATION bin)
