find_package(GTest CONFIG REQUIRED)
include(GoogleTest)

add_subdirectory(geometry)
foreach(dir fitting physics render apps)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
