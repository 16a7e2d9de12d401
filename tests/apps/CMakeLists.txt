# Command-line behaviour of the `superclothoid` tool: runs the built binary.
superclothoid_test(cli_tests SOURCES cli_test.cpp bounded_cli_test.cpp LIBS superclothoid::geometry)
target_compile_definitions(cli_tests PRIVATE
  SUPERCLOTHOID_BINARY="$<TARGET_FILE:superclothoid>"
  SUPERCLOTHOID_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SUPERCLOTHOID_VERSION_STRING="${PROJECT_VERSION}")
add_dependencies(cli_tests superclothoid)
target_link_libraries(cli_tests PRIVATE nlohmann_json::nlohmann_json)
