# Unit tier: pure math, gtest only, milliseconds each. No DDS.
# Add a test with: swarm_unit_test(<name> SOURCES <files> DEPS <core targets>)
function(swarm_unit_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest_main swarm::warnings)
  target_compile_definitions(${name} PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
endfunction()

# --- tests (one line per test executable; append, keep sorted by name) ---
