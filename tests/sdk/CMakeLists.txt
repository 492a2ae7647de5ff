# The installable plugin SDK end to end, as three ctest steps chained by fixtures:
# install this build tree into a prefix, build examples/pd_gravity against it in a separate
# CMake run (same generator, compiler and flags) and install it there, then load the
# installed plugin into a running loop. All of it inside the build tree; no network.
set(sdk_work ${CMAKE_CURRENT_BINARY_DIR}/work)
set(sdk_prefix ${sdk_work}/prefix)
set(sdk_plugin_dir ${sdk_prefix}/${CMAKE_INSTALL_LIBDIR}/purkinje/plugins)
set(sdk_step ${CMAKE_COMMAND}
  -DWORK=${sdk_work} -DPREFIX=${sdk_prefix} -DBUILD_TREE=${PROJECT_BINARY_DIR}
  -DEXAMPLE_SOURCE=${PROJECT_SOURCE_DIR}/examples/pd_gravity -DPLUGIN_DIR=${sdk_plugin_dir}
  -DINCLUDE_DIR=${sdk_prefix}/${CMAKE_INSTALL_INCLUDEDIR}
  -DCMAKE_DIR=${sdk_prefix}/${CMAKE_INSTALL_LIBDIR}/cmake/purkinje
  "-DGENERATOR=${CMAKE_GENERATOR}" -DMAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}
  -DCXX_COMPILER=${CMAKE_CXX_COMPILER} -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
  "-DCXX_FLAGS=${CMAKE_CXX_FLAGS}" "-DMODULE_LINKER_FLAGS=${CMAKE_MODULE_LINKER_FLAGS}")

add_test(NAME sdk.install COMMAND ${sdk_step} -DSTEP=install -P ${CMAKE_CURRENT_SOURCE_DIR}/sdk_step.cmake)
set_tests_properties(sdk.install PROPERTIES FIXTURES_SETUP sdk_prefix TIMEOUT 120)

add_test(NAME sdk.build_example COMMAND ${sdk_step} -DSTEP=build_example -P ${CMAKE_CURRENT_SOURCE_DIR}/sdk_step.cmake)
set_tests_properties(sdk.build_example PROPERTIES
  FIXTURES_REQUIRED sdk_prefix FIXTURES_SETUP sdk_example TIMEOUT 180)

add_executable(purkinje_sdk_tests test_installed_plugin.cpp)
target_link_libraries(purkinje_sdk_tests PRIVATE purkinje::rt_core purkinje::hal_mock GTest::gtest_main)
target_compile_definitions(purkinje_sdk_tests PRIVATE PURKINJE_SDK_PLUGIN_DIR="${sdk_plugin_dir}")
add_test(NAME sdk.load_example COMMAND purkinje_sdk_tests)
set_tests_properties(sdk.load_example PROPERTIES FIXTURES_REQUIRED sdk_example TIMEOUT 60)
