# Benchmarks: one executable per bench_<area>.cpp; they print tables (see docs/PERFORMANCE.md).
find_package(benchmark CONFIG REQUIRED)
file(GLOB SUPERCLOTHOID_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${SUPERCLOTHOID_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE superclothoid_app_support benchmark::benchmark)
  superclothoid_warnings(${name})
endforeach()
