find_package(ZLIB REQUIRED)  # png_test checks the PNG frames' streams with zlib
superclothoid_test(render_tests
  SOURCES renderer_test.cpp shapes_test.cpp sequence_test.cpp chart_test.cpp photo_test.cpp
    png_test.cpp
  LIBS superclothoid::render ZLIB::ZLIB
  LABELS render)
superclothoid_test(render_cli_tests SOURCES render_cli_test.cpp LIBS superclothoid::render
  LABELS render)
target_include_directories(render_cli_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/apps)
target_compile_definitions(render_cli_tests PRIVATE
  SUPERCLOTHOID_BINARY="$<TARGET_FILE:superclothoid>"
  SUPERCLOTHOID_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(render_cli_tests superclothoid)
