# The comparison study (issue 8): model choice, the error metric, and `compare --quick`.
superclothoid_test(study_tests SOURCES study_test.cpp LIBS superclothoid_app_support superclothoid::pipeline TIMEOUT 400)
target_compile_definitions(study_tests PRIVATE
  SUPERCLOTHOID_BINARY="$<TARGET_FILE:superclothoid>"
  SUPERCLOTHOID_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(study_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/apps)
add_dependencies(study_tests superclothoid)
