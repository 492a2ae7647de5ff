# The app's pieces (configuration, trajectories, metrics) and the program as a user runs it.
if(NOT TARGET purkinje::app)
  return()
endif()

# Every room of app/ includes only the rooms above it.
add_test(NAME app.rooms_include_only_rooms_above
  COMMAND ${CMAKE_COMMAND} -DAPP_DIR=${PROJECT_SOURCE_DIR}/app -P ${CMAKE_CURRENT_SOURCE_DIR}/room_includes.cmake)

# The program as the board runs it (the aarch64 preset: under qemu, no simulator): it starts,
# and it finds the three plugins the build made.
if(NOT TARGET purkinje::sim_simbody)
  add_test(NAME app.program_help COMMAND purkinje --help)
  set_tests_properties(app.program_help PROPERTIES PASS_REGULAR_EXPRESSION "run;plugins")
  add_test(NAME app.program_plugins COMMAND purkinje plugins)
  set_tests_properties(app.program_plugins PROPERTIES
    PASS_REGULAR_EXPRESSION "cerebellar +abi [0-9]+.*hold +abi [0-9]+.*position +abi [0-9]+"
    FAIL_REGULAR_EXPRESSION "FAILED")
  add_test(NAME app.program_no_simulator COMMAND purkinje run ${PROJECT_SOURCE_DIR}/config/tasks/circle.yaml --hal sim)
  set_tests_properties(app.program_no_simulator PROPERTIES PASS_REGULAR_EXPRESSION "this build has no simulator")
  return()
endif()

# The tests' helpers (a temp folder, the program run as a user runs it, a child process).
include_directories(${PROJECT_SOURCE_DIR}/tests/support)
foreach(room config trial run experiment tools arm)
  add_subdirectory(${room})
endforeach()
