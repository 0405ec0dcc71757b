# Functional tier: one process, real DDS, its own DDS domain id per test file
# (so concurrent ctest runs do not discover each other), loopback only.
# Add a test with: swarm_functional_test(<name> SOURCES <files> DEPS <targets>)
function(swarm_functional_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest_main swarm::warnings)
  target_compile_definitions(${name} PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} PROPERTIES LABELS functional TIMEOUT 120 DISCOVERY_TIMEOUT 60)
endfunction()

# TEMPORARY, until swarm::dds builds (dds/participant.cpp and friends are in
# progress): the fault-injection transport compiled on its own, as an object
# library linked straight into the tests that need it (test_fault_config in
# tests/unit too). Once swarm::dds builds, replace
# swarm::fault_injection_objects by swarm::dds and delete this block.
add_library(swarm_fault_injection_objects OBJECT ${PROJECT_SOURCE_DIR}/dds/fault_injection.cpp)
add_library(swarm::fault_injection_objects ALIAS swarm_fault_injection_objects)
target_include_directories(swarm_fault_injection_objects PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(swarm_fault_injection_objects PUBLIC fastrtps fastcdr Threads::Threads PRIVATE swarm::warnings)

# --- tests (one line per test executable; keep sorted by name) ---
swarm_functional_test(test_fault_transport SOURCES test_fault_transport.cpp
  DEPS swarm::fault_injection_objects swarm::msgs)
