# One step of the SDK test (cmake -DSTEP=... -P sdk_step.cmake; the variables come from
# tests/sdk/CMakeLists.txt). Fails with the step's output on any error.
cmake_minimum_required(VERSION 3.22)

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "sdk: ${what} failed (${rc}):\n${ARGN}\n${out}\n${err}")
  endif()
endfunction()

function(expect_file path)
  if(NOT EXISTS ${path})
    message(FATAL_ERROR "sdk: expected ${path} after the step, it is missing")
  endif()
endfunction()

if(STEP STREQUAL "install")
  file(REMOVE_RECURSE ${WORK})
  run("installing the build tree" ${CMAKE_COMMAND} --install ${BUILD_TREE} --prefix ${PREFIX})
  expect_file(${INCLUDE_DIR}/purkinje/plugin_api/controller_interface.hpp)
  expect_file(${INCLUDE_DIR}/purkinje/plugin_api/parameters.hpp)
  expect_file(${INCLUDE_DIR}/purkinje/types/joint_types.hpp)
  expect_file(${INCLUDE_DIR}/purkinje/types/error.hpp)
  expect_file(${INCLUDE_DIR}/purkinje/hal_api/hardware_interface.hpp)
  expect_file(${CMAKE_DIR}/purkinjeConfig.cmake)
  expect_file(${CMAKE_DIR}/purkinjeConfigVersion.cmake)
  expect_file(${CMAKE_DIR}/purkinjeTargets.cmake)
  expect_file(${CMAKE_DIR}/PurkinjePlugin.cmake)
  expect_file(${PLUGIN_DIR}/libpurkinje_hold.so)
  # The SDK is the plugin and HAL APIs only: the loop and its services stay inside the program.
  if(EXISTS ${INCLUDE_DIR}/purkinje/loop/control_loop.hpp OR EXISTS ${INCLUDE_DIR}/purkinje/services/plugin_loader.hpp)
    message(FATAL_ERROR "sdk: rt_core internals were installed beside the APIs in ${INCLUDE_DIR}")
  endif()
elseif(STEP STREQUAL "build_example")
  set(build ${WORK}/${EXAMPLE}-build)
  file(REMOVE_RECURSE ${build})
  set(make_program)
  if(MAKE_PROGRAM)
    set(make_program -DCMAKE_MAKE_PROGRAM=${MAKE_PROGRAM})
  endif()
  # The prefix alone must be enough: no package registry, no source-tree paths.
  run("configuring examples/${EXAMPLE} against ${PREFIX}"
      ${CMAKE_COMMAND} -S ${EXAMPLES}/${EXAMPLE} -B ${build} -G ${GENERATOR} ${make_program}
      -DCMAKE_CXX_COMPILER=${CXX_COMPILER} -DCMAKE_BUILD_TYPE=${BUILD_TYPE}
      -DCMAKE_CXX_FLAGS=${CXX_FLAGS} -DCMAKE_MODULE_LINKER_FLAGS=${MODULE_LINKER_FLAGS}
      -DCMAKE_PREFIX_PATH=${PREFIX} -DCMAKE_INSTALL_PREFIX=${PREFIX}
      -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF -DCMAKE_FIND_USE_SYSTEM_PACKAGE_REGISTRY=OFF)
  run("building examples/${EXAMPLE}" ${CMAKE_COMMAND} --build ${build})
  run("installing examples/${EXAMPLE}" ${CMAKE_COMMAND} --install ${build})
  expect_file(${EXPECT})
else()
  message(FATAL_ERROR "sdk_step.cmake: STEP: expected install or build_example, got '${STEP}'")
endif()
