# DDS Security (label security, DDS domains 184-199; docs/security.md):
# credentials refused at start, rogue participants against a secured swarm,
# plaintext on the wire. security_rogue is the attackers' participant.
add_executable(security_rogue security_rogue.cpp)
target_link_libraries(security_rogue PRIVATE swarm::process swarm::dds swarm::msgs swarm::warnings)
find_package(nlohmann_json 3 REQUIRED)
add_executable(test_security test_security.cpp)
target_link_libraries(test_security PRIVATE nlohmann_json::nlohmann_json GTest::gtest_main swarm::warnings)
target_include_directories(test_security PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(test_security PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SWARM_BUILD_DIR="${PROJECT_BINARY_DIR}")
add_dependencies(test_security sim_world agent ground_station security_rogue)
# Under stress-ng --cpu 2 on a loaded 2-core machine OnlyWhoMay took 231 s.
gtest_discover_tests(test_security PROPERTIES LABELS security TIMEOUT 500 DISCOVERY_TIMEOUT 60)
# Across "hosts" (network namespaces, --transport lan), the bridge captured:
# encrypted, and the same flight in plaintext (the capture sees it). Needs
# root; skipped (77) otherwise, like tests/deploy.
foreach(case encrypt plain)
  if(case STREQUAL encrypt)
    set(domain 188)
  else()
    set(domain 189)
  endif()
  add_test(NAME security_netns_${case} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_netns_secured.sh
           ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${domain} ${case})
  set_tests_properties(security_netns_${case} PROPERTIES LABELS security SKIP_RETURN_CODE 77 TIMEOUT 500)
endforeach()
# The dashboard's read-only mode under the observer's credentials (DDS domain 105).
add_executable(test_dashboard_security test_dashboard_security.cpp)
target_link_libraries(test_dashboard_security PRIVATE PkgConfig::HTTPLIB nlohmann_json::nlohmann_json GTest::gtest_main swarm::warnings)
target_include_directories(test_dashboard_security PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests/integration)
target_compile_definitions(test_dashboard_security PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SWARM_BUILD_DIR="${PROJECT_BINARY_DIR}")
add_dependencies(test_dashboard_security sim_world agent ground_station)
gtest_discover_tests(test_dashboard_security PROPERTIES LABELS security TIMEOUT 300 DISCOVERY_TIMEOUT 60)
# make_pki.sh --owner: the credentials of the container user (uid 10001),
# read as that user (DDS domain 191). Needs root; skipped (77) otherwise.
add_test(NAME security_pki_owner COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_pki_owner.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(security_pki_owner PROPERTIES LABELS security SKIP_RETURN_CODE 77 TIMEOUT 120)
