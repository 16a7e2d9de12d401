cmake_minimum_required(VERSION 3.22)
project(superclothoid VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Sketch to animation with super-clothoid rods")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(SUPERCLOTHOID_TOP_LEVEL OFF)
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(SUPERCLOTHOID_TOP_LEVEL ON)
endif()
option(SUPERCLOTHOID_BUILD_TESTS "Build the GoogleTest suite" ${SUPERCLOTHOID_TOP_LEVEL})
option(SUPERCLOTHOID_BUILD_BENCHMARKS "Build the Google Benchmark programs" ${SUPERCLOTHOID_TOP_LEVEL})
option(SUPERCLOTHOID_WERROR "Treat compiler warnings as errors (scripts/test turns it on)" OFF)
option(SUPERCLOTHOID_SANITIZE "Build every target with ASan + UBSan, -O1 -g (scripts/test)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(SuperclothoidHelpers)

# ASan + UBSan on every target, compile and link; undefined behaviour aborts instead of printing
# and going on. -O1 -g1 after the build type's flags: stacks with file and line (-g1 is line
# tables only) at a tolerable speed. UBSan's null and alignment checks are left out: a null
# dereference faults and ASan reports it with its stack anyway, a misaligned access does not
# fault on x86-64, and checking both on every access more than doubled the compile time of the
# Eigen-heavy sources (physics/src/contact.cpp: 79 s of CPU with them, 33 s without).
# The libFuzzer targets are built separately (fuzz/, scripts/fuzz).
if(SUPERCLOTHOID_SANITIZE)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    message(FATAL_ERROR "SUPERCLOTHOID_SANITIZE needs GCC or Clang")
  endif()
  set(SUPERCLOTHOID_SANITIZE_FLAGS
    -fsanitize=address,undefined -fno-sanitize=alignment,null -fno-omit-frame-pointer
    -fno-sanitize-recover=undefined)
  add_compile_options(${SUPERCLOTHOID_SANITIZE_FLAGS} -O1 -g1)
  add_link_options(${SUPERCLOTHOID_SANITIZE_FLAGS})
endif()

find_package(Eigen3 3.3 CONFIG REQUIRED)
find_package(nlohmann_json 3.10 CONFIG REQUIRED)
find_package(Threads REQUIRED)

add_subdirectory(geometry)
add_subdirectory(fitting)
add_subdirectory(physics)
add_subdirectory(render)
add_subdirectory(io)
add_subdirectory(pipeline)
add_subdirectory(study)
add_subdirectory(apps)

if(SUPERCLOTHOID_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# The studio engine's native side (the reference of its WebAssembly build) and its tests.
add_subdirectory(studio/engine)
