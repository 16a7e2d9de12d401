# libFuzzer targets (docs/DESIGN.md 13, docs/performance/fuzz.md). Standalone (the top-level
# CMakeLists does not add this folder); it adds the project's libraries itself, instrumented:
#   cmake -S fuzz -B build-fuzz -DCMAKE_CXX_COMPILER=clang++-14 && cmake --build build-fuzz
# or scripts/fuzz, which builds and runs them. The same fuzz_<name>.cpp files are built again
# under the normal build by tests/fuzz/ with a replay driver (no libFuzzer) that runs each
# corpus file once as a CTest regression test.
cmake_minimum_required(VERSION 3.22)
project(superclothoid_fuzz LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "the fuzz targets need clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14")
endif()

# The library code is instrumented for coverage and address checks, not linked with main().
# Undefined behaviour aborts (counts as a crash) instead of printing and going on: an int
# overflow in the fitter went unnoticed as a mere log line that way.
add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined)
add_link_options(-fsanitize=address,undefined)

get_filename_component(ROOT ${CMAKE_CURRENT_SOURCE_DIR}/.. ABSOLUTE)
set(SUPERCLOTHOID_BUILD_TESTS OFF CACHE BOOL "" FORCE)
set(SUPERCLOTHOID_BUILD_BENCHMARKS OFF CACHE BOOL "" FORCE)
# Only what the targets link is built.
add_subdirectory(${ROOT} superclothoid EXCLUDE_FROM_ALL)
# GCC's -fcx-limited-range (geometry/CMakeLists.txt) is not a clang 14 driver flag; the
# fuzzers check correctness, not speed, so fresnel.cpp is built without it here.
set_source_files_properties(${ROOT}/geometry/src/fresnel.cpp DIRECTORY ${ROOT}/geometry
                            PROPERTIES COMPILE_OPTIONS "")

# The readers without the render library's back ends (Cairo, OSMesa, charts: the slowest part
# of the instrumented build, needed by fuzz_render only): io's sources and the trajectory type.
add_library(fuzz_io STATIC ${ROOT}/io/src/scene_io.cpp ${ROOT}/io/src/trajectory_io.cpp
                           ${ROOT}/render/src/trajectory.cpp)
target_include_directories(fuzz_io PUBLIC ${ROOT}/io/include ${ROOT}/render/include)
target_link_libraries(fuzz_io PUBLIC superclothoid::physics)

# name -> libraries. Keep in step with tests/fuzz/CMakeLists.txt and scripts/fuzz.
set(FUZZ_svg superclothoid::fitting)
set(FUZZ_sketch_json superclothoid::fitting)
set(FUZZ_scene fuzz_io)
set(FUZZ_curves superclothoid::geometry)
set(FUZZ_trajectory fuzz_io)
set(FUZZ_simulate fuzz_io)
set(FUZZ_render superclothoid::io)
foreach(name svg sketch_json scene curves trajectory simulate render)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE ${FUZZ_${name}})
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
