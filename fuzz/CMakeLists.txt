# libFuzzer targets for the sketch readers. Standalone (the top-level CMakeLists does not add
# this folder):
#   cmake -S fuzz -B build-fuzz -DCMAKE_CXX_COMPILER=clang++-14 && cmake --build build-fuzz
# or scripts/fuzz [seconds], which builds and runs both targets.
cmake_minimum_required(VERSION 3.22)
project(superclothoid_fuzz LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

find_package(Eigen3 3.3 CONFIG REQUIRED)
find_package(nlohmann_json 3.10 CONFIG REQUIRED)
find_package(Ceres CONFIG REQUIRED)
find_package(pugixml CONFIG REQUIRED)

get_filename_component(ROOT ${CMAKE_CURRENT_SOURCE_DIR}/.. ABSOLUTE)
file(GLOB GEOMETRY_SOURCES ${ROOT}/geometry/src/*.cpp)
file(GLOB FITTING_SOURCES ${ROOT}/fitting/src/*.cpp)
set(SANITIZE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)

add_library(fuzz_code STATIC ${GEOMETRY_SOURCES} ${FITTING_SOURCES})
target_include_directories(fuzz_code PUBLIC ${ROOT}/geometry/include ${ROOT}/fitting/include
                           PRIVATE ${ROOT}/fitting/src)
target_link_libraries(fuzz_code PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json Ceres::ceres pugixml::pugixml)
# The library code is instrumented for coverage and address checks, not linked with main().
# Undefined behaviour aborts (counts as a crash) instead of printing and going on: an int
# overflow in the fitter went unnoticed as a mere log line that way.
target_compile_options(fuzz_code PRIVATE -fsanitize=fuzzer-no-link,address,undefined
                       -fno-sanitize-recover=undefined)

foreach(target fuzz_svg fuzz_sketch_json)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE fuzz_code)
  target_compile_options(${target} PRIVATE ${SANITIZE})
  target_link_options(${target} PRIVATE ${SANITIZE})
endforeach()
