find_package(GTest REQUIRED)
include(GoogleTest)

# Each part's tests live in their own folder; a folder is added once it has a CMakeLists.
foreach(part support rt_core sim cerebellar app)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
