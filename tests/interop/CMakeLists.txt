# Interoperability (label interop, DDS domains 79-84; docs/interop.md): a
# Cyclone DDS peer of our own (cyclone_peer.c, C, Debian's cyclonedds-dev)
# whose types idlc compiles from the same idl/swarm.idl at build time, run
# against real flights by test_interop.cpp. Without Cyclone (cyclonedds-dev,
# and cyclonedds-tools for idlc; deploy/setup.sh installs both) the rest of the
# build is unchanged and the test reports itself skipped, with the reason.
# The ROS 2 interface package (ros2/swarm_msgs) is generated from the IDL;
# this fails when the two drift apart (no ROS 2 or Cyclone needed).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME Ros2Msgs.MatchTheIdl COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/ros2/swarm_msgs/msg_from_idl.py --check)
  set_tests_properties(Ros2Msgs.MatchTheIdl PROPERTIES LABELS "unit;interop")
endif()

# The golden layout of every wire type (unit: no participant): fails when a
# layout changes without the contract version bump (idl/swarm.idl).
add_executable(test_golden_layout test_golden_layout.cpp)
target_link_libraries(test_golden_layout PRIVATE swarm::msgs GTest::gtest_main swarm::warnings)
target_compile_definitions(test_golden_layout PRIVATE SWARM_GOLDEN_LAYOUT_TABLE="${CMAKE_CURRENT_SOURCE_DIR}/golden_layout.txt")
gtest_discover_tests(test_golden_layout PROPERTIES LABELS "unit;interop" TIMEOUT 60 DISCOVERY_TIMEOUT 60)

# What a process announces (data representation, type and topic names), seen
# by a plain Fast DDS participant: needs no Cyclone.
add_executable(test_wire_format test_wire_format.cpp)
target_link_libraries(test_wire_format PRIVATE swarm::dds swarm::msgs GTest::gtest_main swarm::warnings)
gtest_discover_tests(test_wire_format PROPERTIES LABELS interop TIMEOUT 120 DISCOVERY_TIMEOUT 60)

find_package(CycloneDDS QUIET CONFIG)
find_program(SWARM_CYCLONE_IDLC idlc)
set(reason "")
if(NOT CycloneDDS_FOUND)
  set(reason "Cyclone DDS not found (Debian: apt-get install cyclonedds-dev cyclonedds-tools; deploy/setup.sh)")
elseif(NOT SWARM_CYCLONE_IDLC)
  set(reason "Cyclone's idlc not found (Debian: apt-get install cyclonedds-tools; deploy/setup.sh)")
endif()

if(reason STREQUAL "")
  enable_language(C)
  set(CYCLONE_GEN ${CMAKE_CURRENT_BINARY_DIR}/generated)
  add_custom_command(
    OUTPUT ${CYCLONE_GEN}/swarm.c ${CYCLONE_GEN}/swarm.h
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CYCLONE_GEN}
    # -x appendable: Cyclone's default extensibility set to the XTypes
    # default (XCDR2 for structs), which the IDL must override everywhere: a
    # struct or enum without @final would make this peer speak XCDR2, and the
    # interop tests fail. (With @final on all, the output equals idlc's without -x.)
    COMMAND ${SWARM_CYCLONE_IDLC} -x appendable -o ${CYCLONE_GEN} ${PROJECT_SOURCE_DIR}/idl/swarm.idl
    DEPENDS ${PROJECT_SOURCE_DIR}/idl/swarm.idl
    COMMENT "idlc (Cyclone DDS): generating C types from idl/swarm.idl"
    VERBATIM)
  add_executable(cyclone_peer cyclone_peer.c ${CYCLONE_GEN}/swarm.c)
  target_include_directories(cyclone_peer PRIVATE ${CYCLONE_GEN})
  target_link_libraries(cyclone_peer PRIVATE CycloneDDS::ddsc m)
  target_compile_options(cyclone_peer PRIVATE -Wall -Wextra)
  set_target_properties(cyclone_peer PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON)

  add_executable(test_interop test_interop.cpp)
  target_link_libraries(test_interop PRIVATE nlohmann_json::nlohmann_json GTest::gtest_main swarm::warnings)
  target_compile_definitions(test_interop PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SWARM_BUILD_DIR="${PROJECT_BINARY_DIR}"
                             SWARM_CYCLONE_PEER="$<TARGET_FILE:cyclone_peer>")
  target_include_directories(test_interop PRIVATE ${PROJECT_SOURCE_DIR}/tests/integration)  # process_harness.hpp
  add_dependencies(test_interop sim_world agent ground_station cyclone_peer)
  gtest_discover_tests(test_interop PROPERTIES LABELS interop TIMEOUT 300 DISCOVERY_TIMEOUT 60)
else()
  message(STATUS "interop tests (label interop) skipped: ${reason}")
  # A test that says so (ctest: "Skipped", with this line in its output), so
  # the gap shows in every run's summary instead of silently shrinking the suite.
  add_test(NAME Interop.CycloneDdsSkipped COMMAND sh -c "echo 'interop skipped: ${reason}'; exit 77")
  set_tests_properties(Interop.CycloneDdsSkipped PROPERTIES LABELS interop SKIP_RETURN_CODE 77)
endif()
