# Three header-only APIs, each its own include root, so a plugin can include only the
# plugin API and a HAL backend only the HAL API (the build enforces the layering).
add_library(purkinje_types INTERFACE)
target_include_directories(purkinje_types INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/types/include> $<INSTALL_INTERFACE:include>)
add_library(purkinje::types ALIAS purkinje_types)

add_library(purkinje_plugin_api INTERFACE)
target_include_directories(purkinje_plugin_api INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/plugin_api/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(purkinje_plugin_api INTERFACE purkinje_types)
add_library(purkinje::plugin_api ALIAS purkinje_plugin_api)

add_library(purkinje_hal_api INTERFACE)
target_include_directories(purkinje_hal_api INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/hal_api/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(purkinje_hal_api INTERFACE purkinje_types)
add_library(purkinje::hal_api ALIAS purkinje_hal_api)

# The loop and its lock-free primitives: no Simbody, no DDS, no YAML.
add_library(purkinje_rt_core STATIC
  src/control_loop.cpp
)
target_include_directories(purkinje_rt_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(purkinje_rt_core PUBLIC purkinje_plugin_api purkinje_hal_api Threads::Threads ${CMAKE_DL_LIBS})
add_library(purkinje::rt_core ALIAS purkinje_rt_core)
