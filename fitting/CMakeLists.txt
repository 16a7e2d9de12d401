# Placeholder until the fitting library has sources (see its issue).
add_library(superclothoid_fitting INTERFACE)
add_library(superclothoid::fitting ALIAS superclothoid_fitting)
target_link_libraries(superclothoid_fitting INTERFACE superclothoid::geometry)
