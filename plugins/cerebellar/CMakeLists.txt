# The spiking cerebellum as a static PIC library (tests and benchmarks use it directly),
# linked into the controller plugin module.
add_library(purkinje_cerebellum STATIC
  src/cerebellar_network.cpp
  src/network_checks.cpp
  src/granule_classes.cpp
  src/ltd_history.cpp
  src/fast_network.cpp
  src/climbing_fibre_encoder.cpp
  src/controller_settings.cpp
  src/cerebellar_controller.cpp
  src/weights_file.cpp
  src/memory_need.cpp
  src/dcn_raster.cpp
  src/step_worker.cpp
  src/vector_kernels.cpp
)
# The AVX-512 kernels (x86-64 only; picked at run time when the CPU has AVX-512F). Without
# contraction, as the baseline compiler that builds the reference emits no FMA.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64)$")
  target_sources(purkinje_cerebellum PRIVATE src/vector_kernels_avx512.cpp)
  target_compile_definitions(purkinje_cerebellum PRIVATE PURKINJE_AVX512_KERNELS)
  set_source_files_properties(src/vector_kernels_avx512.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
endif()
target_include_directories(purkinje_cerebellum PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(purkinje_cerebellum PUBLIC purkinje::plugin_api PRIVATE Threads::Threads)
set_target_properties(purkinje_cerebellum PROPERTIES POSITION_INDEPENDENT_CODE ON)
# Lets GCC if-convert the granule loop's selects around a division and vectorise it; the
# network never relies on floating-point traps.
set_source_files_properties(src/cerebellar_network.cpp src/vector_kernels.cpp PROPERTIES COMPILE_OPTIONS -fno-trapping-math)
add_library(purkinje::cerebellum ALIAS purkinje_cerebellum)

purkinje_add_controller_plugin(cerebellar src/plugin.cpp)
target_link_libraries(purkinje_controller_cerebellar PRIVATE purkinje_cerebellum)

if(PURKINJE_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_executable(bench_cerebellar_network bench/bench_cerebellar_network.cpp)
    target_link_libraries(bench_cerebellar_network PRIVATE purkinje_cerebellum benchmark::benchmark)
  endif()
endif()
