hvio_add_test(test_cli SOURCES test_cli.cpp test_demo.cpp DEPENDS hvio::core)
target_compile_definitions(test_cli PRIVATE HVIO_EXE="$<TARGET_FILE:hvio>")
add_dependencies(test_cli hvio)
