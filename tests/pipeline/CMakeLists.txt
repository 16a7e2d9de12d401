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
target_compile_definitions(drawing_tests PRIVATE SUPERCLOTHOID_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Frame 1 of every bundled drawing against librsvg's picture of it (rsvg-convert).
superclothoid_test(drawing_pictures_tests SOURCES drawing_pictures_test.cpp
  LIBS superclothoid::render TIMEOUT 600)
target_include_directories(drawing_pictures_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/apps)
target_compile_definitions(drawing_pictures_tests PRIVATE
  SUPERCLOTHOID_BINARY="$<TARGET_FILE:superclothoid>"
  SUPERCLOTHOID_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(drawing_pictures_tests superclothoid)
# Drawings with a photograph (docs/DESIGN.md 9.3): the <image> and its traced parts.
superclothoid_test(photo_svg_tests SOURCES photo_svg_test.cpp LIBS superclothoid::pipeline)
target_compile_definitions(photo_svg_tests PRIVATE SUPERCLOTHOID_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
