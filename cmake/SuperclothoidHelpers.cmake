# Shared build helpers: warnings, one-line test registration.

# superclothoid_warnings(target): the project's warning set, clean by policy; errors with
# SUPERCLOTHOID_WERROR (scripts/test).
function(superclothoid_warnings target)
  target_compile_options(${target} PRIVATE
    $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic>)
  if(SUPERCLOTHOID_WERROR)
    target_compile_options(${target} PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Werror>)
  endif()
endfunction()

# superclothoid_test_optimization(target): a test executable's own sources at -O1 in Release.
# They set up cases and assert; the work they check runs in the libraries, built at the build
# type's -O3. -O1 compiles a test source 30-37% faster (tests/physics/rod_test.cpp 20.7 ->
# 13.0 s of CPU, tests/pipeline/drawing_test.cpp 11.0 -> 7.9 s; 52 of the ~150 sources
# scripts/test compiles are tests). Results do not change: no -ffast-math at any level, and
# x86-64's default target has no FMA to contract into. The sanitized build keeps its -O1 -g1.
function(superclothoid_test_optimization target)
  if(NOT SUPERCLOTHOID_SANITIZE)
    target_compile_options(${target} PRIVATE $<$<CONFIG:Release>:-O1>)
  endif()
endfunction()

# superclothoid_library(name SOURCES ... DEPS ...): a library target per folder,
# superclothoid_<name> with the alias superclothoid::<name> and include/ public.
function(superclothoid_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(superclothoid_${name} ${ARG_SOURCES})
  add_library(superclothoid::${name} ALIAS superclothoid_${name})
  target_include_directories(superclothoid_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
  target_link_libraries(superclothoid_${name} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  set_target_properties(superclothoid_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  superclothoid_warnings(superclothoid_${name})
endfunction()

# superclothoid_test(name SOURCES ... LIBS ... [LABELS ...]): one GoogleTest executable,
# registered with CTest test by test (gtest_discover_tests). Every test also carries its
# executable's name as a label, so `ctest -L '^fitting_tests$'` runs one executable.
function(superclothoid_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  superclothoid_warnings(${name})
  superclothoid_test_optimization(${name})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_LIST ${name}_TESTS
    PROPERTIES TIMEOUT ${ARG_TIMEOUT})
  # Labels are set after discovery: gtest_discover_tests passes PROPERTIES on as one flat list,
  # so a list of labels would keep only its first element.
  set(labels ${ARG_LABELS} ${name})
  set(labels_file ${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake)
  file(WRITE ${labels_file}
    "if(NOT \"\${${name}_TESTS}\" STREQUAL \"\")\n"
    "  set_tests_properties(\${${name}_TESTS} PROPERTIES LABELS \"${labels}\")\n"
    "endif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${labels_file})
endfunction()
