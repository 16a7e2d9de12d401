# The `superclothoid` command-line tool. Each subcommand lives in its own cmd_<name>.cpp and
# registers itself (apps/command.h), so commands are added without touching a shared list.
find_package(CLI11 CONFIG REQUIRED)

file(GLOB SUPERCLOTHOID_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
file(GLOB SUPERCLOTHOID_APP_SUPPORT CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)

add_library(superclothoid_app_support STATIC ${SUPERCLOTHOID_APP_SUPPORT} command.cpp)
target_include_directories(superclothoid_app_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(superclothoid_app_support PUBLIC
  superclothoid::geometry superclothoid::fitting superclothoid::physics superclothoid::render
  superclothoid::io superclothoid::pipeline superclothoid::study CLI11::CLI11 Threads::Threads)
target_compile_definitions(superclothoid_app_support PUBLIC
  SUPERCLOTHOID_VERSION="${PROJECT_VERSION}")
superclothoid_warnings(superclothoid_app_support)

add_executable(superclothoid main.cpp ${SUPERCLOTHOID_COMMAND_SOURCES})
target_link_libraries(superclothoid PRIVATE superclothoid_app_support)
superclothoid_warnings(superclothoid)

if(SUPERCLOTHOID_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
