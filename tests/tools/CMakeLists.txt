riemesh_test(tools_cli_test cli_test.cpp run_cli.cpp LIBS riemesh::core)
target_compile_definitions(tools_cli_test PRIVATE RIEMESH_CLI="$<TARGET_FILE:riemesh>")
add_dependencies(tools_cli_test riemesh)
