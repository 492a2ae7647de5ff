# Allocation counting for RT-path tests; link it into a test executable only.
add_library(purkinje_test_alloc_guard STATIC alloc_guard.cpp)
target_include_directories(purkinje_test_alloc_guard PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# The replacements must not be folded into builtins the compiler assumes it knows.
target_compile_options(purkinje_test_alloc_guard PRIVATE -fno-builtin)
