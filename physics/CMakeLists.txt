# Rod models, time stepping, forces, constraints, contact, statics and inverse statics, the
# typed scene and its simulation (docs/DESIGN.md, sections 4-7); every src/*.cpp is a source.
file(GLOB SUPERCLOTHOID_PHYSICS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
superclothoid_library(physics
  SOURCES ${SUPERCLOTHOID_PHYSICS_SOURCES}
  DEPS superclothoid::geometry Eigen3::Eigen Threads::Threads)
