superclothoid_test(inverse_statics_tests SOURCES inverse_statics_test.cpp
  LIBS superclothoid::physics)
target_include_directories(inverse_statics_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
