# The installable SDK end to end, as ctest steps chained by fixtures: install this build tree
# into a prefix, build examples/pd_gravity (a controller plugin) and examples/pendulum_hal (a
# HAL backend) against it, each in a separate CMake run (same generator, compiler and flags),
# and install them there, then load each into a loop. All of it inside the build tree; no network.
set(sdk_work ${CMAKE_CURRENT_BINARY_DIR}/work)
set(sdk_prefix ${sdk_work}/prefix)
set(sdk_plugin_dir ${sdk_prefix}/${CMAKE_INSTALL_LIBDIR}/purkinje/plugins)
set(sdk_step ${CMAKE_COMMAND}
  -DWORK=${sdk_work} -DPREFIX=${sdk_prefix} -DBUILD_TREE=${PROJECT_BINARY_DIR}
  -DEXAMPLES=${PROJECT_SOURCE_DIR}/examples -DPLUGIN_DIR=${sdk_plugin_dir}
  -DINCLUDE_DIR=${sdk_prefix}/${CMAKE_INSTALL_INCLUDEDIR}
  -DCMAKE_DIR=${sdk_prefix}/${CMAKE_INSTALL_LIBDIR}/cmake/purkinje
  "-DGENERATOR=${CMAKE_GENERATOR}" -DMAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}
  -DCXX_COMPILER=${CMAKE_CXX_COMPILER} -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
  "-DCXX_FLAGS=${CMAKE_CXX_FLAGS}" "-DMODULE_LINKER_FLAGS=${CMAKE_MODULE_LINKER_FLAGS}")

add_test(NAME sdk.install COMMAND ${sdk_step} -DSTEP=install -P ${CMAKE_CURRENT_SOURCE_DIR}/sdk_step.cmake)
set_tests_properties(sdk.install PROPERTIES FIXTURES_SETUP sdk_prefix TIMEOUT 120)

add_test(NAME sdk.build_example COMMAND ${sdk_step} -DSTEP=build_example -DEXAMPLE=pd_gravity
  -DEXPECT=${sdk_plugin_dir}/libpurkinje_pd_gravity.so -P ${CMAKE_CURRENT_SOURCE_DIR}/sdk_step.cmake)
set_tests_properties(sdk.build_example PROPERTIES
  FIXTURES_REQUIRED sdk_prefix FIXTURES_SETUP sdk_example TIMEOUT 180)

add_executable(purkinje_sdk_tests test_installed_plugin.cpp)
target_link_libraries(purkinje_sdk_tests PRIVATE purkinje::rt_core purkinje::hal_mock GTest::gtest_main)
target_compile_definitions(purkinje_sdk_tests PRIVATE PURKINJE_SDK_PLUGIN_DIR="${sdk_plugin_dir}")
add_test(NAME sdk.load_example COMMAND purkinje_sdk_tests)
set_tests_properties(sdk.load_example PROPERTIES FIXTURES_REQUIRED sdk_example TIMEOUT 60)

# The HAL backend example: dlopened from the prefix, it runs under the build tree's loop.
add_test(NAME sdk.build_hal_example COMMAND ${sdk_step} -DSTEP=build_example -DEXAMPLE=pendulum_hal
  -DEXPECT=${sdk_prefix}/${CMAKE_INSTALL_LIBDIR}/purkinje/examples/libpurkinje_pendulum_hal.so
  -P ${CMAKE_CURRENT_SOURCE_DIR}/sdk_step.cmake)
set_tests_properties(sdk.build_hal_example PROPERTIES
  FIXTURES_REQUIRED sdk_prefix FIXTURES_SETUP sdk_hal_example TIMEOUT 180)

add_executable(purkinje_sdk_hal_tests test_installed_hal.cpp)
target_link_libraries(purkinje_sdk_hal_tests PRIVATE purkinje::rt_core GTest::gtest_main ${CMAKE_DL_LIBS})
target_include_directories(purkinje_sdk_hal_tests PRIVATE ${PROJECT_SOURCE_DIR}/examples/pendulum_hal)
target_compile_definitions(purkinje_sdk_hal_tests PRIVATE
  PURKINJE_SDK_PLUGIN_DIR="${sdk_plugin_dir}"
  PURKINJE_SDK_HAL_MODULE="${sdk_prefix}/${CMAKE_INSTALL_LIBDIR}/purkinje/examples/libpurkinje_pendulum_hal.so")
add_test(NAME sdk.load_hal_example COMMAND purkinje_sdk_hal_tests)
set_tests_properties(sdk.load_hal_example PROPERTIES FIXTURES_REQUIRED sdk_hal_example TIMEOUT 60)
