# The studio engine (docs/DESIGN.md, 14). Two ways in:
# - from the project's CMakeLists.txt (native): the engine as a library, the native probe the
#   node tests compare against (engine_probe) and the CTest tests of label `studio`;
# - as its own project under emscripten (scripts/build: emcmake cmake -S studio/engine):
#   engine.js + engine.wasm from the same library sources (geometry, fitting without the SVG
#   reader, physics, io's scene reader/writer, pipeline's drawing assembly), nothing else.
cmake_minimum_required(VERSION 3.22)

if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  project(superclothoid_engine VERSION 0.1.0 LANGUAGES CXX)
  if(NOT EMSCRIPTEN)
    message(FATAL_ERROR "studio/engine on its own is the WebAssembly build: "
                        "configure it with emcmake (scripts/build does)")
  endif()
  if(NOT CMAKE_BUILD_TYPE)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
  endif()
  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS OFF)
  get_filename_component(root ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)

  # Header search path: Eigen, and copies of the two other header-only dependencies, never
  # /usr/include as a whole (its glibc and libstdc++ headers would shadow emscripten's).
  set(SUPERCLOTHOID_EIGEN_DIR /usr/include/eigen3 CACHE PATH "Eigen's headers")
  set(SUPERCLOTHOID_CERES_TINY_SOLVER /usr/include/ceres/tiny_solver.h CACHE FILEPATH
      "Ceres' header-only TinySolver")
  set(SUPERCLOTHOID_NLOHMANN_DIR /usr/include/nlohmann CACHE PATH "nlohmann-json's headers")
  set(thirdparty ${CMAKE_BINARY_DIR}/thirdparty)
  file(COPY ${SUPERCLOTHOID_CERES_TINY_SOLVER} DESTINATION ${thirdparty}/ceres)
  file(COPY ${SUPERCLOTHOID_NLOHMANN_DIR} DESTINATION ${thirdparty})

  # Every source of the libraries the engine needs, from their folders (no list to keep in
  # step): fitting without its SVG reader (svg*.cpp, pugixml), io without the trajectory
  # file (render's types).
  file(GLOB geometry_sources CONFIGURE_DEPENDS ${root}/geometry/src/*.cpp)
  file(GLOB fitting_sources CONFIGURE_DEPENDS ${root}/fitting/src/*.cpp)
  list(FILTER fitting_sources EXCLUDE REGEX "/svg[^/]*\\.cpp$")
  file(GLOB physics_sources CONFIGURE_DEPENDS ${root}/physics/src/*.cpp)
  set(io_sources ${root}/io/src/scene_io.cpp ${root}/io/src/photo_hint.cpp)
  # The whole-drawing assembly of `animate` (assembleScene: the drawing rules and the model
  # choice) without the renderer: photo.cpp (picture decoding) is replaced by photo_absent.cpp.
  set(pipeline_sources ${root}/pipeline/src/assemble.cpp ${root}/pipeline/src/drawing.cpp
                       ${root}/pipeline/src/model_choice.cpp)
  # The model-choice table, generated as the native build does (pipeline/CMakeLists.txt).
  set(model_front ${root}/docs/results/model_choice.json)
  set(model_table ${CMAKE_BINARY_DIR}/generated/model_choice_table.inc)
  add_custom_command(
    OUTPUT ${model_table}
    COMMAND ${CMAKE_COMMAND} -DINPUT=${model_front} -DOUTPUT=${model_table}
            -P ${root}/cmake/model_choice_table.cmake
    DEPENDS ${model_front} ${root}/cmake/model_choice_table.cmake
    COMMENT "Generating the model-choice table from ${model_front}"
    VERBATIM)

  # C++ exceptions (every InputError): WebAssembly exception handling by default (Debian ships
  # libc++ built for it, libc++-except.a; node >= 17 and Chromium >= 95 run it), or
  # emscripten's JavaScript-based catching (SUPERCLOTHOID_WASM_EH=OFF), which wraps every call
  # that may unwind in a JavaScript trampoline: 1.2-1.4x slower here (docs/PERFORMANCE.md).
  option(SUPERCLOTHOID_WASM_EH "WebAssembly exception handling (-fwasm-exceptions)" ON)
  if(SUPERCLOTHOID_WASM_EH)
    set(eh_compile -fwasm-exceptions)
    set(eh_link -fwasm-exceptions)
  else()
    set(eh_compile -fexceptions)
    set(eh_link -sDISABLE_EXCEPTION_CATCHING=0)
  endif()

  add_executable(engine
    ${geometry_sources} ${fitting_sources} ${physics_sources} ${io_sources}
    ${pipeline_sources} ${model_table}
    engine.cpp bindings.cpp svg_absent.cpp photo_absent.cpp)
  target_include_directories(engine PRIVATE
    ${root}/geometry/include ${root}/fitting/include ${root}/fitting/src
    ${root}/physics/include ${root}/io/include ${root}/render/include
    ${root}/pipeline/include ${root}/pipeline/src ${CMAKE_BINARY_DIR}/generated
    ${SUPERCLOTHOID_EIGEN_DIR} ${thirdparty})
  target_compile_definitions(engine PRIVATE SUPERCLOTHOID_VERSION="${PROJECT_VERSION}")
  # The project's warning set (superclothoid_warnings); -Wno-deprecated-declarations is a
  # precaution for the third-party headers under clang 14 (the native build is GCC's).
  target_compile_options(engine PRIVATE -O2 ${eh_compile} -Wall -Wextra -Wpedantic
                                        -Wno-deprecated-declarations)
  if(SUPERCLOTHOID_WERROR)
    target_compile_options(engine PRIVATE -Werror)
  endif()
  target_link_options(engine PRIVATE
    -O2 ${eh_compile} --bind
    -sMODULARIZE=1 -sEXPORT_NAME=createSuperclothoid
    -sALLOW_MEMORY_GROWTH=1 -sENVIRONMENT=web,worker,node
    ${eh_link})
  set_target_properties(engine PROPERTIES SUFFIX ".js")
  return()
endif()

# Native: the same engine code, for the probe the node tests and the benchmark run.
add_library(superclothoid_studio_engine STATIC engine.cpp)
target_include_directories(superclothoid_studio_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(superclothoid_studio_engine PUBLIC
  superclothoid::fitting superclothoid::physics superclothoid::io superclothoid::pipeline)
target_compile_definitions(superclothoid_studio_engine PRIVATE
  SUPERCLOTHOID_VERSION="${PROJECT_VERSION}")
superclothoid_warnings(superclothoid_studio_engine)

add_executable(engine_probe engine_probe.cpp)
target_link_libraries(engine_probe PRIVATE superclothoid_studio_engine)
superclothoid_warnings(engine_probe)

# The node tests of the WebAssembly engine against this native one (label `studio`): skipped
# (exit 77) when node or the WebAssembly build (scripts/build, with emcc) is missing.
if(SUPERCLOTHOID_BUILD_TESTS)
  find_program(SUPERCLOTHOID_NODE node)
  foreach(name engine_compare engine_behaviour)
    if(SUPERCLOTHOID_NODE)
      add_test(NAME studio_${name}
               COMMAND ${SUPERCLOTHOID_NODE} --no-experimental-fetch
                       ${PROJECT_SOURCE_DIR}/tests/studio/${name}.js ${CMAKE_BINARY_DIR})
    else()
      add_test(NAME studio_${name}
               COMMAND sh -c "echo 'skipped: node not found (scripts/setup installs emscripten, which brings it)'; exit 77")
    endif()
    set_tests_properties(studio_${name} PROPERTIES LABELS studio SKIP_RETURN_CODE 77 TIMEOUT 300)
  endforeach()
endif()
