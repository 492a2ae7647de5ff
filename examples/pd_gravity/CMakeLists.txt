# An out-of-tree controller plugin: it needs only the installed purkinje SDK.
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<purkinje prefix> && cmake --build build
cmake_minimum_required(VERSION 3.22)
project(purkinje_pd_gravity VERSION 0.1.0 LANGUAGES CXX)

find_package(purkinje 0.1 REQUIRED)

purkinje_add_controller_plugin(pd_gravity pd_gravity_controller.cpp)
target_compile_options(purkinje_controller_pd_gravity PRIVATE -Wall -Wextra -Wpedantic)
