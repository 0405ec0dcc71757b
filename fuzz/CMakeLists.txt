# libFuzzer targets, built with clang (the main build uses g++, and libFuzzer
# needs clang's -fsanitize=fuzzer). A separate project so that its compiler
# and sanitizer flags never touch the main build:
#
#   cmake -S fuzz -B build/fuzz -DCMAKE_CXX_COMPILER=clang++-14 && cmake --build build/fuzz -j2
#   fuzz/run_fuzzer.sh build/fuzz fuzz_scenario 60       # or see tests/integration (label fuzz)
#
# Targets:
#   fuzz_scenario       parse_scenario on arbitrary bytes (fuzz_scenario.cpp)
#   fuzz_samples        CDR payloads through SafePubSubType + dds::check_sample (fuzz_samples.cpp)
#   fuzz_dashboard_requests  the dashboard's POST bodies through request_from_json and injection_event (fuzz_dashboard_requests.cpp)
#   make_sample_corpus  writes fuzz/corpus/samples/ (not instrumented)
# The core and dds sources are compiled again here with the sanitizers; the
# list mirrors core/CMakeLists.txt and dds/CMakeLists.txt (only what the two
# targets reach). The message types are generated from idl/swarm.idl here too.
cmake_minimum_required(VERSION 3.22)
project(quadswarm_fuzz LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "fuzz/ needs clang for -fsanitize=fuzzer (configure with -DCMAKE_CXX_COMPILER=clang++-14)")
endif()

get_filename_component(SWARM_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/.. ABSOLUTE)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_program(FASTDDSGEN fastddsgen REQUIRED)

# Message types, generated into this build tree.
set(GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated/fastddsgen)  # as idl/CMakeLists.txt
set(GEN_SOURCES ${GEN_DIR}/swarm.cxx ${GEN_DIR}/swarmPubSubTypes.cxx)
add_custom_command(
  OUTPUT ${GEN_SOURCES} ${GEN_DIR}/swarm.h ${GEN_DIR}/swarmPubSubTypes.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${GEN_DIR}
  COMMAND ${FASTDDSGEN} -replace -d ${GEN_DIR} ${SWARM_ROOT}/idl/swarm.idl > ${GEN_DIR}/fastddsgen.log
  DEPENDS ${SWARM_ROOT}/idl/swarm.idl
  COMMENT "fastddsgen (fuzz): generating C++ types from idl/swarm.idl"
  VERBATIM)

# Sanitizers: address + undefined behaviour, every report fatal. vptr is off
# because yaml-cpp and Fast DDS are not instrumented.
set(SANITIZE -fsanitize=address,undefined -fno-sanitize=vptr -fno-sanitize-recover=all)
set(INSTRUMENT ${SANITIZE} -fsanitize=fuzzer-no-link -g -O1 -fno-omit-frame-pointer)

# Every pure library in core/: the list is taken from the tree, so a new
# module (the safety filter was one) cannot be left out of the fuzz link.
file(GLOB CORE_SOURCES CONFIGURE_DEPENDS ${SWARM_ROOT}/core/*.cpp)

add_library(fuzz_core STATIC ${CORE_SOURCES})
target_include_directories(fuzz_core PUBLIC ${SWARM_ROOT})
target_compile_options(fuzz_core PRIVATE ${INSTRUMENT})
target_link_libraries(fuzz_core PUBLIC Eigen3::Eigen yaml-cpp)

add_library(fuzz_msgs STATIC ${GEN_SOURCES} ${SWARM_ROOT}/dds/translators.cpp)
target_include_directories(fuzz_msgs PUBLIC ${SWARM_ROOT}/idl/include ${CMAKE_CURRENT_BINARY_DIR}/generated ${SWARM_ROOT})
target_compile_options(fuzz_msgs PRIVATE ${INSTRUMENT})
target_link_libraries(fuzz_msgs PUBLIC fuzz_core fastrtps fastcdr)

find_package(nlohmann_json 3 REQUIRED)
foreach(target fuzz_scenario fuzz_samples fuzz_dashboard_requests)
  add_executable(${target} ${target}.cpp)
  target_compile_options(${target} PRIVATE ${INSTRUMENT})
  target_link_options(${target} PRIVATE ${SANITIZE} -fsanitize=fuzzer)
endforeach()
target_link_libraries(fuzz_scenario PRIVATE fuzz_core)
target_link_libraries(fuzz_samples PRIVATE fuzz_msgs)
target_sources(fuzz_dashboard_requests PRIVATE ${SWARM_ROOT}/ground_station/dashboard_model.cpp ${SWARM_ROOT}/ground_station/injection.cpp)
target_link_libraries(fuzz_dashboard_requests PRIVATE fuzz_core nlohmann_json::nlohmann_json)

add_executable(make_sample_corpus make_sample_corpus.cpp ${GEN_SOURCES})
target_include_directories(make_sample_corpus PRIVATE ${SWARM_ROOT}/idl/include ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(make_sample_corpus PRIVATE fastrtps fastcdr)
