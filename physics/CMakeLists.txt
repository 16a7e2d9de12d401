# Placeholder until the physics library has sources (see its issue).
add_library(superclothoid_physics INTERFACE)
add_library(superclothoid::physics ALIAS superclothoid_physics)
target_link_libraries(superclothoid_physics INTERFACE superclothoid::geometry)
