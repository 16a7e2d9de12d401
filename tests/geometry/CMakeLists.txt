superclothoid_test(geometry_tests
  SOURCES fresnel_test.cpp clothoid_test.cpp curve_test.cpp bezier_test.cpp curves_file_test.cpp
  LIBS superclothoid::geometry)
