superclothoid_library(geometry
  SOURCES
    src/fresnel.cpp
    src/clothoid.cpp
    src/curve.cpp
    src/bezier.cpp
    src/input_error.cpp
    src/json_view.cpp
    src/curves_file.cpp
    src/obstacle.cpp
  DEPS Eigen3::Eigen nlohmann_json::nlohmann_json)
# std::complex multiplication without the C99 Annex G inf/nan recovery calls (__muldc3):
# every value here is finite by construction, and the calls cost ~3x on the hot path.
set_source_files_properties(src/fresnel.cpp PROPERTIES COMPILE_OPTIONS "-fcx-limited-range")
