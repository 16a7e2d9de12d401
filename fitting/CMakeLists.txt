# Fitting: sketch readers (JSON, SVG) and the least-squares fit of strokes with G2 clothoid
# splines, G1 arc splines and polylines (Levenberg-Marquardt by Ceres' header-only TinySolver;
# the Ceres target brings its include directories).
find_package(Ceres CONFIG REQUIRED)
find_package(pugixml CONFIG REQUIRED)

superclothoid_library(fitting
  SOURCES src/sketch_json.cpp src/svg.cpp src/svg_path.cpp src/svg_style.cpp src/svg_page.cpp src/preprocess.cpp
          src/tangent_sweep.cpp src/curve_jacobian.cpp src/foot_projection.cpp src/spline_cost.cpp
          src/levenberg_marquardt.cpp src/angle_segmentation.cpp src/spline_fit.cpp src/fit.cpp
  DEPS superclothoid::geometry
  PRIVATE_DEPS Ceres::ceres pugixml::pugixml)
# The tests reach the internals (fit_internal.h and the parts of the fit) through this folder.
target_include_directories(superclothoid_fitting PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
