# Fitting: one test file per part of the least-squares fit (tangent sweep, curve Jacobian, foot
# projection, spline cost, Levenberg-Marquardt, angle segmentation), synthetic fits with a
# known truth, pre-processing, sketch readers, CLI.
superclothoid_test(fitting_tests
  SOURCES tangent_sweep_test.cpp curve_jacobian_test.cpp foot_projection_test.cpp spline_cost_test.cpp
          levenberg_marquardt_test.cpp angle_segmentation_test.cpp fit_test.cpp sketch_test.cpp
          svg_test.cpp
  LIBS superclothoid::fitting)
target_include_directories(fitting_tests PRIVATE ${PROJECT_SOURCE_DIR}/fitting/src
                           ${PROJECT_SOURCE_DIR}/tests/support)
target_compile_definitions(fitting_tests PRIVATE SUPERCLOTHOID_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The fit command, run as a binary.
superclothoid_test(fitting_cli_tests SOURCES cli_fit_test.cpp LIBS superclothoid::geometry)
target_include_directories(fitting_cli_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/apps)
target_compile_definitions(fitting_cli_tests PRIVATE
  SUPERCLOTHOID_BINARY="$<TARGET_FILE:superclothoid>"
  SUPERCLOTHOID_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(fitting_cli_tests superclothoid)
