# The mock backend: a HAL backend, so it sees only the HAL API.
add_library(purkinje_hal_mock STATIC src/mock_hardware.cpp)
target_include_directories(purkinje_hal_mock PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(purkinje_hal_mock PUBLIC purkinje::hal_api)
add_library(purkinje::hal_mock ALIAS purkinje_hal_mock)
