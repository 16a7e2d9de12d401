# The `superclothoid` command-line tool. Each subcommand lives in its own cmd_<name>.cpp and
# registers itself (apps/command.h), so commands are added without touching a shared list.
find_package(CLI11 CONFIG REQUIRED)

file(GLOB SUPERCLOTHOID_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
file(GLOB SUPERCLOTHOID_APP_SUPPORT CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)

# The studio's server (docs/DESIGN.md 15) needs Debian's cpp-httplib (libcpp-httplib-dev, a
# shared library built with OpenSSL, zlib and Brotli: its pkg-config flags must be used, they
# change the classes' layout). Without it the tool has no `studio` command.
find_package(PkgConfig)
if(PkgConfig_FOUND)
  pkg_check_modules(CPP_HTTPLIB IMPORTED_TARGET cpp-httplib)
  pkg_check_modules(ZLIB_PC IMPORTED_TARGET zlib)
endif()
if(CPP_HTTPLIB_FOUND AND ZLIB_PC_FOUND)
  set(SUPERCLOTHOID_STUDIO ON)
  message(STATUS "superclothoid studio: cpp-httplib ${CPP_HTTPLIB_VERSION}")
else()
  set(SUPERCLOTHOID_STUDIO OFF)
  list(FILTER SUPERCLOTHOID_COMMAND_SOURCES EXCLUDE REGEX "cmd_studio\\.cpp$")
  message(STATUS "superclothoid studio: off (install libcpp-httplib-dev)")
endif()
set(SUPERCLOTHOID_STUDIO ${SUPERCLOTHOID_STUDIO} PARENT_SCOPE)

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
if(SUPERCLOTHOID_STUDIO)
  file(GLOB SUPERCLOTHOID_STUDIO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/studio/*.cpp)
  add_library(superclothoid_studio STATIC ${SUPERCLOTHOID_STUDIO_SOURCES})
  target_link_libraries(superclothoid_studio PUBLIC superclothoid_app_support
    PkgConfig::CPP_HTTPLIB PkgConfig::ZLIB_PC)
  superclothoid_warnings(superclothoid_studio)
  # The page is served from the source tree, the engine from the build tree (scripts/build
  # copies engine.js and engine.wasm there); --assets and --engine override them.
  target_compile_definitions(superclothoid PRIVATE
    SUPERCLOTHOID_STUDIO_ASSETS="${PROJECT_SOURCE_DIR}/studio/web"
    SUPERCLOTHOID_STUDIO_ENGINE="${PROJECT_BINARY_DIR}/studio/engine")
  target_link_libraries(superclothoid PRIVATE superclothoid_studio)
endif()
superclothoid_warnings(superclothoid)

if(SUPERCLOTHOID_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
