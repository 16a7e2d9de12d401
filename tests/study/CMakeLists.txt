# The comparison study: each section's runner on a small configuration against closed forms,
# the report template, the model choice and its generated table, and `compare --quick`.
superclothoid_test(study_tests SOURCES study_test.cpp runners_test.cpp report_test.cpp
  LIBS superclothoid::study superclothoid::pipeline superclothoid_app_support TIMEOUT 400)
target_compile_definitions(study_tests PRIVATE
  SUPERCLOTHOID_BINARY="$<TARGET_FILE:superclothoid>"
  SUPERCLOTHOID_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SUPERCLOTHOID_MODEL_FRONT="${SUPERCLOTHOID_MODEL_FRONT}")
target_include_directories(study_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/apps)
add_dependencies(study_tests superclothoid)
