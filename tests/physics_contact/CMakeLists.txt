# Constraints and frictional contact (docs/DESIGN.md, Constraints and contact): the solver,
# loop closure, friction closed forms, penetration, rolling vs sliding, scene errors, samples.
superclothoid_test(physics_contact_tests
  SOURCES contact_solver_test.cpp constraints_test.cpp friction_test.cpp scene_contact_test.cpp
          samples_test.cpp layers_test.cpp jacobian_test.cpp polygon_test.cpp matrix_free_test.cpp
  LIBS superclothoid::physics superclothoid::io
  LABELS physics contact)
target_compile_definitions(physics_contact_tests PRIVATE
  SUPERCLOTHOID_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(physics_contact_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
