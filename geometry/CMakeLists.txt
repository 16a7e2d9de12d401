superclothoid_library(geometry
  SOURCES
    src/fresnel.cpp
    src/clothoid.cpp
    src/curve.cpp
    src/bezier.cpp
    src/json_view.cpp
    src/curves_file.cpp
  DEPS Eigen3::Eigen nlohmann_json::nlohmann_json)
