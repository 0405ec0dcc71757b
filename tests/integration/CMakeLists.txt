# Functional tier: one process, real DDS, its own DDS domain id per test file
# (so concurrent ctest runs do not discover each other), loopback only.
# Add a test with: swarm_functional_test(<name> SOURCES <files> DEPS <targets>)
function(swarm_functional_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest_main swarm::warnings)
  target_compile_definitions(${name} PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} PROPERTIES LABELS functional TIMEOUT 120 DISCOVERY_TIMEOUT 60)
  add_dependencies(tier_functional ${name})
endfunction()

# --- tests (one line per test executable; keep sorted by name) ---
swarm_functional_test(test_fault_config SOURCES test_fault_config.cpp DEPS swarm::dds)  # links Fast DDS: not unit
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
  add_dependencies(tier_multiprocess ${name})
endfunction()
swarm_process_test(test_swarm_processes SOURCES test_swarm_processes.cpp DEPS swarm::inprocess_run swarm::scenario swarm::dds swarm::msgs)
swarm_process_test(test_mission SOURCES test_mission.cpp DEPS swarm::inprocess_run swarm::scenario swarm::dds)
swarm_process_test(test_run_records SOURCES test_run_records.cpp DEPS swarm::scenario swarm::msgs)
swarm_process_test(test_bad_input SOURCES test_bad_input.cpp DEPS mission_client swarm::process swarm::scenario)
swarm_process_test(test_plot_run SOURCES test_plot_run.cpp)
swarm_process_test(test_realtime_options SOURCES test_realtime_options.cpp DEPS swarm::process)
# Discovery follows the star: agents never discover each other (domains 87, 89).
swarm_process_test(test_discovery SOURCES test_discovery.cpp)
# One agent process per vehicle at swarm size: 100 processes in lockstep, 30
# in realtime (domains 91, 94). Labels multiprocess and scale; alone on the
# machine (RUN_SERIAL): it starts 101 processes on 2 cores.
add_executable(test_process_scale test_process_scale.cpp)
target_link_libraries(test_process_scale PRIVATE nlohmann_json::nlohmann_json GTest::gtest_main swarm::warnings)
target_compile_definitions(test_process_scale PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SWARM_BUILD_DIR="${PROJECT_BINARY_DIR}")
add_dependencies(test_process_scale sim_world agent ground_station)
gtest_discover_tests(test_process_scale PROPERTIES LABELS "multiprocess;scale" TIMEOUT 300 RUN_SERIAL TRUE DISCOVERY_TIMEOUT 60)
add_dependencies(tier_multiprocess test_process_scale)

# --- robustness (kill / restart, faults, hostile samples, fuzzing) ---
swarm_functional_test(test_hostile_samples SOURCES test_hostile_samples.cpp DEPS swarm::dds swarm::msgs)
swarm_process_test(test_robustness SOURCES test_robustness.cpp DEPS swarm::inprocess_run swarm::scenario)
# Fuzzing (label fuzz): fuzz/ is its own CMake project built with clang
# (-fsanitize=fuzzer,address,undefined), configured into build/fuzz by the
# first test; each target then runs 20 s on its checked-in seed corpus
# (fuzz/corpus/) and fails on any finding. Run longer: fuzz/run_fuzzer.sh.
find_program(SWARM_FUZZ_CXX NAMES clang++-14 clang++)
if(SWARM_FUZZ_CXX)
  set(SWARM_FUZZ_BUILD ${PROJECT_BINARY_DIR}/fuzz)
  add_test(NAME fuzz_build COMMAND bash -c
    "'${CMAKE_COMMAND}' -S '${PROJECT_SOURCE_DIR}/fuzz' -B '${SWARM_FUZZ_BUILD}' -DCMAKE_CXX_COMPILER='${SWARM_FUZZ_CXX}' > /dev/null && '${CMAKE_COMMAND}' --build '${SWARM_FUZZ_BUILD}' -j2")
  set_tests_properties(fuzz_build PROPERTIES LABELS fuzz FIXTURES_SETUP swarm_fuzz_targets TIMEOUT 900)
  foreach(target fuzz_scenario fuzz_samples fuzz_dashboard_requests)
    add_test(NAME ${target} COMMAND ${PROJECT_SOURCE_DIR}/fuzz/run_fuzzer.sh ${SWARM_FUZZ_BUILD} ${target} 20)
    set_tests_properties(${target} PROPERTIES LABELS fuzz FIXTURES_REQUIRED swarm_fuzz_targets TIMEOUT 120)
  endforeach()
else()
  message(STATUS "clang++ not found: fuzz tests (label fuzz) skipped; deploy/setup.sh installs clang-14")
endif()
# Latency and loss in simulated time (lockstep), domains 205-216.
swarm_process_test(test_simulated_faults SOURCES test_simulated_faults.cpp DEPS swarm::inprocess_run swarm::scenario swarm::link_faults)
# Its sweep test runs bench/inprocess_faults through deploy/robustness_sweep.sh.
if(SWARM_BUILD_BENCH)
  add_dependencies(test_simulated_faults inprocess_faults)
else()
  target_compile_definitions(test_simulated_faults PRIVATE SWARM_NO_BENCH=1)
endif()
# The dashboard (ground_station serve): its HTTP API against a flying swarm, domains 100-103.
swarm_process_test(test_dashboard SOURCES test_dashboard.cpp DEPS PkgConfig::HTTPLIB)
