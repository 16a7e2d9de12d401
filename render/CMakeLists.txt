# Placeholder until the render library has sources (see its issue).
add_library(superclothoid_render INTERFACE)
add_library(superclothoid::render ALIAS superclothoid_render)
target_link_libraries(superclothoid_render INTERFACE superclothoid::geometry)
