# libFuzzer targets, one per loader of outside input (docs/bad-input.md). Built only by the
# "fuzz" preset (clang; everything instrumented with -fsanitize=fuzzer-no-link,address,undefined),
# run by tests/fuzz/run.sh over the committed corpus/<target>/ seeds. Each target compiles
# the loader's sources itself, so the fuzz build makes none of the program's other parts.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "PURKINJE_BUILD_FUZZ needs clang's libFuzzer: configure with `cmake --preset fuzz`")
endif()

find_package(yaml-cpp REQUIRED)
find_package(CycloneDDS REQUIRED)
set(app_src ${PROJECT_SOURCE_DIR}/app)

function(purkinje_add_fuzzer name)
  add_executable(fuzz_${name} fuzz_${name}.cpp ${ARGN})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(purkinje_fuzz fuzz_${name})
endfunction()
add_custom_target(purkinje_fuzz)

# The task file (and the arm file it names, and its identified dynamics), the trajectory files.
add_library(purkinje_fuzz_app_loaders STATIC
  ${app_src}/config/yaml_reader.cpp ${app_src}/config/arm_config_file.cpp ${app_src}/config/identified_dynamics_file.cpp
  ${app_src}/config/task_config.cpp ${app_src}/trial/trajectory.cpp)
target_include_directories(purkinje_fuzz_app_loaders PUBLIC ${app_src})
target_link_libraries(purkinje_fuzz_app_loaders PUBLIC purkinje::sim_config purkinje::plugin_api yaml-cpp)

purkinje_add_fuzzer(task_config)
target_link_libraries(fuzz_task_config PRIVATE purkinje_fuzz_app_loaders)
target_compile_definitions(fuzz_task_config PRIVATE PURKINJE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")

# The sweep file of `experiment sweep`.
purkinje_add_fuzzer(sweep_file ${app_src}/experiment/sweep_file.cpp)
target_link_libraries(fuzz_sweep_file PRIVATE purkinje_fuzz_app_loaders)
target_compile_definitions(fuzz_sweep_file PRIVATE PURKINJE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")

purkinje_add_fuzzer(trajectory)
target_link_libraries(fuzz_trajectory PRIVATE purkinje_fuzz_app_loaders)

purkinje_add_fuzzer(identified_dynamics)
target_link_libraries(fuzz_identified_dynamics PRIVATE purkinje_fuzz_app_loaders)

# The URDF chain: urdfdom and Simbody's small-matrix headers (SimTKcommon), no Simbody model.
if(PURKINJE_BUILD_SIM)
  find_package(Simbody REQUIRED)
  find_package(urdfdom REQUIRED)
  find_package(console_bridge REQUIRED)
  purkinje_add_fuzzer(urdf ${PROJECT_SOURCE_DIR}/sim_simbody/src/urdf_chain.cpp)
  target_include_directories(fuzz_urdf PRIVATE ${PROJECT_SOURCE_DIR}/sim_simbody/include)
  target_link_libraries(fuzz_urdf PRIVATE purkinje::types SimTKcommon urdfdom::urdfdom_model console_bridge::console_bridge)
  set_target_properties(fuzz_urdf PROPERTIES CXX_STANDARD 17)  # Simbody 3.7 under C++20: see sim_simbody/
  # SimTK's Mat reads a row as a Row<> laid over its storage, which object-size flags on every
  # rotation (Mat.h:770): the check is off for this target only.
  target_compile_options(fuzz_urdf PRIVATE -fno-sanitize=object-size)
endif()

# The DDS configuration file (the app's reader and the backend's check of the wire settings).
purkinje_add_fuzzer(dds_config ${app_src}/config/dds_config_file.cpp ${app_src}/config/yaml_reader.cpp
  ${PROJECT_SOURCE_DIR}/hal/dds/src/dds_config.cpp ${PROJECT_SOURCE_DIR}/hal/dds/src/ros_environment.cpp)
target_include_directories(fuzz_dds_config PRIVATE ${app_src} ${PROJECT_SOURCE_DIR}/hal/dds/include)
target_link_libraries(fuzz_dds_config PRIVATE purkinje::types yaml-cpp)

# The cerebellum's weights file (its learned state).
purkinje_add_fuzzer(weights ${PROJECT_SOURCE_DIR}/plugins/cerebellar/src/weights_file.cpp)
target_include_directories(fuzz_weights PRIVATE ${PROJECT_SOURCE_DIR}/plugins/cerebellar/include)
target_link_libraries(fuzz_weights PRIVATE purkinje::types)

# The run record and the checkpoint's progress record that `run --resume` reads.
purkinje_add_fuzzer(checkpoint ${app_src}/run/checkpoint.cpp)
target_include_directories(fuzz_checkpoint PRIVATE ${app_src})
target_link_libraries(fuzz_checkpoint PRIVATE purkinje::types)

# A recording of the real arm for validate-dynamics.
purkinje_add_fuzzer(recording ${PROJECT_SOURCE_DIR}/sim_simbody/validation/src/dynamics_recording.cpp)
target_include_directories(fuzz_recording PRIVATE ${PROJECT_SOURCE_DIR}/sim_simbody/validation/include)
target_link_libraries(fuzz_recording PRIVATE purkinje::types)

# The DDS backend's check of a received JointState (the generated C type, no participant).
purkinje_add_fuzzer(dds_state ${PROJECT_SOURCE_DIR}/hal/dds/src/joint_state_matching.cpp)
target_include_directories(fuzz_dds_state PRIVATE ${PROJECT_SOURCE_DIR}/hal/dds/src)
target_link_libraries(fuzz_dds_state PRIVATE purkinje::types purkinje_hal_dds_wire_headers CycloneDDS::ddsc)
