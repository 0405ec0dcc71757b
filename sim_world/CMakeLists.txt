# sim_world's parts, DDS-free and unit-tested on their own (tests/unit/test_sim_world_parts.cpp).
add_library(sim_world_parts STATIC command_inbox.cpp realtime_pacer.cpp run_stats.cpp)
add_library(swarm::sim_world_parts ALIAS sim_world_parts)
target_include_directories(sim_world_parts PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sim_world_parts PUBLIC swarm::formation swarm::quadrotor_dynamics swarm::link_faults
  nlohmann_json::nlohmann_json PRIVATE swarm::pacing spdlog::spdlog swarm::warnings)

add_library(sim_world_node STATIC sim_world_node.cpp sim_world_listeners.cpp mission_mirror.cpp view_publisher.cpp)
target_include_directories(sim_world_node PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sim_world_node PUBLIC swarm::dds swarm::world swarm::scenario swarm::mission_keeper swarm::link_faults swarm::agent_cycle
  sim_world_parts swarm::progress PRIVATE swarm::provenance nlohmann_json::nlohmann_json swarm::warnings)

add_executable(sim_world main.cpp)
target_link_libraries(sim_world PRIVATE sim_world_node swarm::process swarm::warnings)
