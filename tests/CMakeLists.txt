find_package(GTest CONFIG REQUIRED)
include(GoogleTest)

# Every tests/<area>/ with a CMakeLists.txt is a suite (mirroring the library folders).
file(GLOB SUPERCLOTHOID_TEST_DIRS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${SUPERCLOTHOID_TEST_DIRS})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
