# Browser tier (label browser, DDS domains 104 and 107): the dashboard page in Debian's
# chromium, headless, driven by puppeteer-core from npm (deploy/setup_browser.sh
# installs it into ~/.cache/quadswarm/npm; the browser is /usr/bin/chromium,
# never a download). Skipped with the reason when one of them is missing.
add_executable(test_dashboard_browser test_dashboard_browser.cpp)
target_link_libraries(test_dashboard_browser PRIVATE PkgConfig::HTTPLIB nlohmann_json::nlohmann_json GTest::gtest_main swarm::warnings)
target_include_directories(test_dashboard_browser PRIVATE ${PROJECT_SOURCE_DIR}/tests/integration)
target_compile_definitions(test_dashboard_browser PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SWARM_BUILD_DIR="${PROJECT_BINARY_DIR}")
add_dependencies(test_dashboard_browser sim_world agent ground_station)
gtest_discover_tests(test_dashboard_browser PROPERTIES LABELS browser TIMEOUT 600 DISCOVERY_TIMEOUT 60
  SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
