# Reading and writing the scene and trajectory files (JSON <-> the typed values of physics
# and render). The curves file is geometry's (curves_file.h), sketches are fitting's.
superclothoid_library(io
  SOURCES
    src/scene_io.cpp
    src/trajectory_io.cpp
    src/photo_hint.cpp
  DEPS superclothoid::physics superclothoid::render nlohmann_json::nlohmann_json)
