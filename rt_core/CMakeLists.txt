# Three header-only APIs, each its own include root, so a plugin can include only the
# plugin API and a HAL backend only the HAL API (the build enforces the layering).
add_library(purkinje_types INTERFACE)
target_include_directories(purkinje_types INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/types/include> $<INSTALL_INTERFACE:include>)
# The plugin API headers need C++17 (an out-of-tree plugin inherits that, not our C++20).
target_compile_features(purkinje_types INTERFACE cxx_std_17)
set_target_properties(purkinje_types PROPERTIES EXPORT_NAME types)
add_library(purkinje::types ALIAS purkinje_types)

add_library(purkinje_plugin_api INTERFACE)
target_include_directories(purkinje_plugin_api INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/plugin_api/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(purkinje_plugin_api INTERFACE purkinje_types)
set_target_properties(purkinje_plugin_api PROPERTIES EXPORT_NAME plugin_api)
add_library(purkinje::plugin_api ALIAS purkinje_plugin_api)

add_library(purkinje_hal_api INTERFACE)
target_include_directories(purkinje_hal_api INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/hal_api/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(purkinje_hal_api INTERFACE purkinje_types)
set_target_properties(purkinje_hal_api PROPERTIES EXPORT_NAME hal_api)
add_library(purkinje::hal_api ALIAS purkinje_hal_api)

# The lock-free hand-over primitives (SPSC ring, latest-value box): header-only, no deps, so
# a HAL backend with threads of its own can use them without seeing the loop.
add_library(purkinje_lockfree INTERFACE)
target_include_directories(purkinje_lockfree INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/lockfree/include)
add_library(purkinje::lockfree ALIAS purkinje_lockfree)

# JSON string quoting shared by every part that writes JSON (off-RT text, no deps).
add_library(purkinje_json INTERFACE)
target_include_directories(purkinje_json INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/json/include)
add_library(purkinje::json ALIAS purkinje_json)

# What runs on the RT thread: the loop, the command guard, the tick statistics.
add_library(purkinje_loop STATIC
  loop/src/command_guard.cpp
  loop/src/control_loop.cpp
  loop/src/tick_stats.cpp
)
target_include_directories(purkinje_loop PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/loop/include)
target_link_libraries(purkinje_loop PUBLIC purkinje_plugin_api purkinje_hal_api purkinje_lockfree Threads::Threads)
add_library(purkinje::loop ALIAS purkinje_loop)

# The off-RT services that serve the loop: control socket, controller registry, plugin
# loader, RT thread set-up, telemetry logger. They may block, allocate and log; the loop never
# waits on them.
add_library(purkinje_services STATIC
  services/src/control_channel.cpp
  services/src/control_client.cpp
  services/src/control_socket.cpp
  services/src/load_worker.cpp
  services/src/controller_manager.cpp
  services/src/plugin_loader.cpp
  services/src/rt_setup.cpp
  services/src/telemetry_logger.cpp
)
target_include_directories(purkinje_services PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/services/include)
target_link_libraries(purkinje_services PUBLIC purkinje_loop PRIVATE purkinje_json ${CMAKE_DL_LIBS})
set_source_files_properties(services/src/plugin_loader.cpp PROPERTIES COMPILE_DEFINITIONS
  "PURKINJE_PLUGIN_INSTALL_FULL_DIR=\"${CMAKE_INSTALL_FULL_LIBDIR}/purkinje/plugins\"")
add_library(purkinje::services ALIAS purkinje_services)

# Both, for the program and the tests that compose a loop with its services.
add_library(purkinje_rt_core INTERFACE)
target_link_libraries(purkinje_rt_core INTERFACE purkinje_loop purkinje_services)
add_library(purkinje::rt_core ALIAS purkinje_rt_core)
