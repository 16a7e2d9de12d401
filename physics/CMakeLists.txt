# Rod models, time stepping, forces, scenes (DESIGN.md section 4). Later parts (constraints,
# contact, inverse statics) add their sources to src/ and are picked up by the glob.
file(GLOB SUPERCLOTHOID_PHYSICS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
superclothoid_library(physics
  SOURCES ${SUPERCLOTHOID_PHYSICS_SOURCES}
  DEPS superclothoid::geometry Eigen3::Eigen)
