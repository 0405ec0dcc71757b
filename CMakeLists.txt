cmake_minimum_required(VERSION 3.22)
project(quadswarm VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(SWARM_BUILD_TESTS "Build the test suite" ON)
option(SWARM_BUILD_BENCH "Build the benchmarks" ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(spdlog REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_package(Threads REQUIRED)
find_package(nlohmann_json 3 REQUIRED)  # run summaries and statistics (JSON files)

# Floating point as the source writes it: no contraction of a*b + c into one
# fused multiply-add. GCC contracts by default (-ffp-contract=fast, also for
# C++ in ISO mode) wherever the instruction set has an FMA: with -march=haswell
# or later, -march=native, on aarch64. The default x86-64 target has none, so
# this changes no instruction of this build; it keeps a lockstep run's states
# the same bits on any -march and on aarch64 hosts (docs/deployment.md,
# "Identical across hosts"). After CMAKE_CXX_FLAGS on the command line: a
# user's -march there cannot bring contraction back.
add_compile_options(-ffp-contract=off)

# Warnings for our own targets only (generated code is compiled without -Werror).
add_library(swarm_warnings INTERFACE)
target_compile_options(swarm_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
add_library(swarm::warnings ALIAS swarm_warnings)

add_subdirectory(core)        # pure, DDS-free math: potential field, control, dynamics
add_subdirectory(idl)         # generated types + topic names + QoS profiles (swarm_msgs)
add_subdirectory(dds)         # participant factory, translators, fault-injection transport
add_subdirectory(process)     # what the three mains share: exit codes, flags, environment, signals
add_subdirectory(sim_world)
add_subdirectory(agents)
add_subdirectory(ground_station)
include(cmake/install.cmake)  # cmake --install: the quadswarm package (docs/extending.md)

if(SWARM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SWARM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
