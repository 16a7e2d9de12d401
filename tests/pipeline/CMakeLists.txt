# The whole pipeline (docs/DESIGN.md, From sketch to scene): scene assembly from sketches,
# samples standing as drawn, `superclothoid animate` on every sample.
superclothoid_test(pipeline_tests SOURCES pipeline_test.cpp LIBS superclothoid::pipeline
  TIMEOUT 600)
target_include_directories(pipeline_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/apps)
target_compile_definitions(pipeline_tests PRIVATE
  SUPERCLOTHOID_BINARY="$<TARGET_FILE:superclothoid>"
  SUPERCLOTHOID_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(pipeline_tests superclothoid)
# Whole drawings (docs/DESIGN.md 9.2): roles, connectivity, the assembly standing as drawn.
superclothoid_test(drawing_tests SOURCES drawing_test.cpp LIBS superclothoid::pipeline)
