superclothoid_test(inverse_statics_tests SOURCES inverse_statics_test.cpp
  LIBS superclothoid::physics)
