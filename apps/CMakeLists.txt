# The `superclothoid` command-line tool. Each subcommand lives in its own cmd_<name>.cpp and
# registers itself (apps/command.h), so commands are added without touching a shared list.
find_package(CLI11 CONFIG REQUIRED)

file(GLOB SUPERCLOTHOID_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
file(GLOB SUPERCLOTHOID_APP_SUPPORT CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)

add_library(superclothoid_app_support STATIC ${SUPERCLOTHOID_APP_SUPPORT} command.cpp)
target_include_directories(superclothoid_app_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(superclothoid_app_support PUBLIC
  superclothoid::geometry superclothoid::fitting superclothoid::physics superclothoid::render
  superclothoid::study CLI11::CLI11 Threads::Threads)
target_compile_definitions(superclothoid_app_support PUBLIC
  SUPERCLOTHOID_VERSION="${PROJECT_VERSION}")
superclothoid_warnings(superclothoid_app_support)

# The model-choice table (support/model_choice.cpp) is generated into the build tree from the
# front the comparison study measured, model_choice.json, at build time: re-running
# `superclothoid compare -o docs/results` and building updates it, with no reconfigure.
set(SUPERCLOTHOID_MODEL_FRONT ${PROJECT_SOURCE_DIR}/docs/results/model_choice.json CACHE FILEPATH
    "Measured front (model_choice.json, written by superclothoid compare) for chooseModel")
set(SUPERCLOTHOID_MODEL_CHOICE_TABLE ${CMAKE_BINARY_DIR}/generated/model_choice_table.inc)
add_custom_command(
  OUTPUT ${SUPERCLOTHOID_MODEL_CHOICE_TABLE}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${SUPERCLOTHOID_MODEL_FRONT}
          -DOUTPUT=${SUPERCLOTHOID_MODEL_CHOICE_TABLE}
          -P ${PROJECT_SOURCE_DIR}/study/cmake/model_choice_table.cmake
  DEPENDS ${SUPERCLOTHOID_MODEL_FRONT} ${PROJECT_SOURCE_DIR}/study/cmake/model_choice_table.cmake
  COMMENT "Generating the model-choice table from ${SUPERCLOTHOID_MODEL_FRONT}"
  VERBATIM)
target_sources(superclothoid_app_support PRIVATE ${SUPERCLOTHOID_MODEL_CHOICE_TABLE})
target_include_directories(superclothoid_app_support PRIVATE ${CMAKE_BINARY_DIR}/generated)

add_executable(superclothoid main.cpp ${SUPERCLOTHOID_COMMAND_SOURCES})
target_link_libraries(superclothoid PRIVATE superclothoid_app_support)
superclothoid_warnings(superclothoid)

if(SUPERCLOTHOID_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
