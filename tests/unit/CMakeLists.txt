# Unit tier (label unit): pure math, gtest only, milliseconds each, no DDS
# library linked. Closed-loop flights of whole swarms in one process (seconds
# to minutes: the paper's scenarios, the 25-vehicle grid, disturbances) carry
# the label closedloop instead (LABEL closedloop).
# Add a test with: swarm_unit_test(<name> SOURCES <files> DEPS <core targets> [LABEL closedloop])
function(swarm_unit_test name)
  cmake_parse_arguments(ARG "" "LABEL" "SOURCES;DEPS" ${ARGN})
  if(NOT ARG_LABEL)
    set(ARG_LABEL unit)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest_main swarm::warnings)
  target_compile_definitions(${name} PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} PROPERTIES LABELS ${ARG_LABEL} DISCOVERY_TIMEOUT 60)
  add_dependencies(tier_${ARG_LABEL} ${name})
endfunction()

# --- tests (one line per test executable; append, keep sorted by name) ---
swarm_unit_test(test_potential_field SOURCES test_potential_field.cpp DEPS swarm::potential_field)
swarm_unit_test(test_flocking SOURCES test_flocking.cpp DEPS swarm::flocking)
swarm_unit_test(test_flocking_flight SOURCES test_flocking_flight.cpp DEPS swarm::flocking swarm::inprocess_run swarm::scenario LABEL closedloop)
swarm_unit_test(test_nested_saturation SOURCES test_nested_saturation.cpp DEPS swarm::nested_saturation)
swarm_unit_test(test_altitude_yaw SOURCES test_altitude_yaw.cpp DEPS swarm::altitude_yaw swarm::quadrotor_dynamics)
swarm_unit_test(test_quadrotor_dynamics SOURCES test_quadrotor_dynamics.cpp DEPS swarm::quadrotor_dynamics)
swarm_unit_test(test_single_vehicle SOURCES test_single_vehicle.cpp DEPS swarm::agent_cycle swarm::world swarm::formation_controller)
swarm_unit_test(test_paper_scenario SOURCES test_paper_scenario.cpp DEPS swarm::inprocess_run swarm::scenario swarm::world swarm::formation_metrics LABEL closedloop)
swarm_unit_test(test_formation_shapes SOURCES test_formation_shapes.cpp DEPS swarm::formation)
swarm_unit_test(test_formation_realisability SOURCES test_formation_realisability.cpp DEPS swarm::formation)
swarm_unit_test(test_scenario SOURCES test_scenario.cpp DEPS swarm::scenario)
swarm_unit_test(test_metrics SOURCES test_metrics.cpp DEPS swarm::formation_metrics)
swarm_unit_test(test_world SOURCES test_world.cpp DEPS swarm::world)
swarm_unit_test(test_sparse_grid SOURCES test_sparse_grid.cpp DEPS swarm::inprocess_run swarm::scenario LABEL closedloop)
swarm_unit_test(test_disturbances SOURCES test_disturbances.cpp DEPS swarm::inprocess_run swarm::scenario swarm::world LABEL closedloop)
swarm_unit_test(test_link_faults SOURCES test_link_faults.cpp DEPS swarm::link_faults swarm::inprocess_run swarm::scenario LABEL closedloop)
swarm_unit_test(test_run_summary SOURCES test_run_summary.cpp DEPS run_recorder nlohmann_json::nlohmann_json)
swarm_unit_test(test_formation_stability SOURCES test_formation_stability.cpp DEPS swarm::formation_stability swarm::safety_filter)
swarm_unit_test(test_safety_filter SOURCES test_safety_filter.cpp DEPS swarm::safety_filter swarm::inprocess_run swarm::scenario swarm::campaign swarm::world)
swarm_unit_test(test_campaign SOURCES test_campaign.cpp DEPS swarm::campaign)
swarm_unit_test(test_bending_flight SOURCES test_bending_flight.cpp DEPS swarm::inprocess_run swarm::scenario LABEL closedloop)
swarm_unit_test(test_formation_bending SOURCES test_formation_bending.cpp DEPS swarm::formation swarm::formation_controller swarm::formation_stability)
swarm_unit_test(test_formation_redeal SOURCES test_formation_redeal.cpp DEPS swarm::formation)
swarm_unit_test(test_slot_assignment SOURCES test_slot_assignment.cpp DEPS swarm::formation swarm::formation_metrics swarm::scenario)
swarm_unit_test(test_pacing SOURCES test_pacing.cpp DEPS swarm::pacing)
swarm_unit_test(test_mission_keeper SOURCES test_mission_keeper.cpp DEPS swarm::mission_keeper swarm::link_faults swarm::scenario)
swarm_unit_test(test_sim_world_parts SOURCES test_sim_world_parts.cpp DEPS swarm::sim_world_parts nlohmann_json::nlohmann_json)
swarm_unit_test(test_spatial_grid SOURCES test_spatial_grid.cpp DEPS swarm::spatial_grid)
swarm_unit_test(test_neighbour_search SOURCES test_neighbour_search.cpp DEPS swarm::agent_cycle swarm::formation swarm::world)
swarm_unit_test(test_agent_views SOURCES test_agent_views.cpp DEPS swarm::agent_cycle swarm::formation swarm::inprocess_run swarm::scenario)
swarm_unit_test(test_swarm_scale SOURCES test_swarm_scale.cpp DEPS swarm::inprocess_run swarm::scenario LABEL closedloop)

# deploy/sanitizers/triage.py decides which ThreadSanitizer reports fail a
# sanitizer run: a report in our code must fail it (a real race and a
# lock cycle with one of our locks among Fast DDS's), one inside uninstrumented
# Fast DDS only must not. Recorded reports in tests/data/sanitizers.
find_package(Python3 COMPONENTS Interpreter REQUIRED)
set(SWARM_TRIAGE ${PROJECT_SOURCE_DIR}/deploy/sanitizers/triage.py)
set(SWARM_TSAN_DATA ${PROJECT_SOURCE_DIR}/tests/data/sanitizers)
add_test(NAME sanitizer_triage_own_race_and_cycle_fail COMMAND ${Python3_EXECUTABLE} ${SWARM_TRIAGE} ${SWARM_TSAN_DATA}/tsan_own_code.txt)
add_test(NAME sanitizer_triage_own_lock_in_fast_dds_cycle_fails COMMAND ${Python3_EXECUTABLE} ${SWARM_TRIAGE} ${SWARM_TSAN_DATA}/tsan_mixed_cycle.txt)
set_tests_properties(sanitizer_triage_own_race_and_cycle_fail PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "triage: 2 report\\(s\\) in our code, 0 in third-party")
set_tests_properties(sanitizer_triage_own_lock_in_fast_dds_cycle_fails PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "triage: 1 report\\(s\\) in our code, 0 in third-party")
add_test(NAME sanitizer_triage_fast_dds_only_passes COMMAND ${Python3_EXECUTABLE} ${SWARM_TRIAGE} ${SWARM_TSAN_DATA}/tsan_third_party.txt)
set_tests_properties(sanitizer_triage_fast_dds_only_passes PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "triage: 0 report\\(s\\) in our code, 2 in third-party")
swarm_unit_test(test_dashboard_model SOURCES test_dashboard_model.cpp DEPS dashboard_model injection nlohmann_json::nlohmann_json)

# Every script of deploy/ and bench/: --help exits 0 with its usage and starts
# nothing; an option without its value is one line and exit 2 (the script says how).
add_test(NAME scripts_help_and_missing_values COMMAND ${PROJECT_SOURCE_DIR}/tests/unit/test_scripts_cli.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(scripts_help_and_missing_values PROPERTIES LABELS unit TIMEOUT 120)

# No function of the product over 80 lines of C++ or 60 of deploy/'s shell.
add_test(NAME function_lengths COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/unit/check_function_lengths.py ${PROJECT_SOURCE_DIR})
set_tests_properties(function_lengths PROPERTIES LABELS unit TIMEOUT 60)
# Every link, path and #anchor README.md and docs/*.md name exists
# (tests/docs/check_links.py); the negative control is a tree with four broken ones.
add_test(NAME docs_links COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/docs/check_links.py ${PROJECT_SOURCE_DIR})
add_test(NAME docs_links_finds_broken_references COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/docs/check_links.py
  ${PROJECT_SOURCE_DIR}/tests/data/docs_links_broken)
set_tests_properties(docs_links PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION ", 0 problem\\(s\\)")
set_tests_properties(docs_links_finds_broken_references PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "check_links: [0-9]+ links and paths in 2 pages, 4 problem\\(s\\)")
swarm_unit_test(test_progress SOURCES test_progress.cpp DEPS swarm::progress)
swarm_unit_test(test_provenance SOURCES test_provenance.cpp DEPS swarm::provenance)
