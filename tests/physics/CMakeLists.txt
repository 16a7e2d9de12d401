# Physics: rod properties (quadrature, finite differences), validation against the elastica,
# time stepping and scenes; the `simulate` command in its own executable (it needs the tool).
superclothoid_test(physics_tests
  SOURCES rod_test.cpp validation_test.cpp stepper_test.cpp scene_test.cpp integrator_test.cpp
    limits_test.cpp
  LIBS superclothoid::physics superclothoid::io
  LABELS physics)
target_include_directories(physics_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)

superclothoid_test(physics_cli_tests
  SOURCES simulate_cli_test.cpp
  LIBS nlohmann_json::nlohmann_json
  LABELS physics)
target_compile_definitions(physics_cli_tests PRIVATE
  SUPERCLOTHOID_BINARY="$<TARGET_FILE:superclothoid>"
  SUPERCLOTHOID_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(physics_cli_tests superclothoid)
target_include_directories(physics_cli_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/apps)
