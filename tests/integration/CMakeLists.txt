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

# --- tests (one line per test executable; keep sorted by name) ---
swarm_functional_test(test_fault_transport SOURCES test_fault_transport.cpp
  DEPS swarm::dds swarm::msgs)

# Multi-process / closed-loop tier: the real executables launched together.
find_package(nlohmann_json 3 REQUIRED)
function(swarm_process_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} nlohmann_json::nlohmann_json GTest::gtest_main swarm::warnings)
  target_compile_definitions(${name} PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SWARM_BUILD_DIR="${PROJECT_BINARY_DIR}")
  add_dependencies(${name} sim_world agent ground_station)
  gtest_discover_tests(${name} PROPERTIES LABELS multiprocess TIMEOUT 300 DISCOVERY_TIMEOUT 60)
endfunction()
swarm_process_test(test_swarm_processes SOURCES test_swarm_processes.cpp DEPS swarm::inprocess_run swarm::scenario)
swarm_process_test(test_mission SOURCES test_mission.cpp DEPS swarm::inprocess_run swarm::scenario swarm::dds)
