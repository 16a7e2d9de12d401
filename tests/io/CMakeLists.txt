# The scene and trajectory files: reading, writing, and errors that name the file and path.
superclothoid_test(io_tests
  SOURCES trajectory_io_test.cpp scene_io_test.cpp
  LIBS superclothoid::io
  LABELS io)
target_compile_definitions(io_tests PRIVATE SUPERCLOTHOID_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
