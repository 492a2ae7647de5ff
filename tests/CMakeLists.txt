find_package(GTest REQUIRED)
include(GoogleTest)

# Each part's tests live in their own folder; a folder is added once it has a CMakeLists.
set(parts support rt_core cerebellar dds app)
# The SDK test builds an example in a second, host-side CMake run that knows no toolchain.
if(NOT CMAKE_CROSSCOMPILING)
  list(APPEND parts sdk)
endif()
if(PURKINJE_BUILD_SIM)
  list(APPEND parts sim sim_validation)
endif()
foreach(part ${parts})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
