superclothoid_test(geometry_tests
  SOURCES fresnel_test.cpp clothoid_test.cpp curve_test.cpp bezier_test.cpp curves_file_test.cpp
          angles_test.cpp gauss_legendre_test.cpp bounded_test.cpp obstacle_test.cpp
  LIBS superclothoid::geometry)
target_include_directories(geometry_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
