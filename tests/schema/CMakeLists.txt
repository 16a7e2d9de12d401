# The JSON formats: every bundled sample and every file the tool writes (fit, simulate,
# animate --no-video on the samples) validates against its schema in docs/schemas/; the
# scene.json animate writes reproduces its run; the schema and the scene reader agree on
# small scenes (validate_formats.py says which).
# Needs python3 with jsonschema (Debian: python3-jsonschema, installed by scripts/setup).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME schema_validation
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/validate_formats.py
            --source ${PROJECT_SOURCE_DIR} --tool $<TARGET_FILE:superclothoid>)
else()
  add_test(NAME schema_validation
    COMMAND ${CMAKE_COMMAND} -E echo "schema_validation: python3 not found (scripts/setup)")
  set_tests_properties(schema_validation PROPERTIES FAIL_REGULAR_EXPRESSION "not found")
endif()
set_tests_properties(schema_validation PROPERTIES LABELS schema TIMEOUT 300)
