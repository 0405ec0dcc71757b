add_library(sim_world_node STATIC sim_world_node.cpp)
target_include_directories(sim_world_node PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sim_world_node PUBLIC swarm::dds swarm::world swarm::scenario swarm::link_faults swarm::pacing swarm::progress
  PRIVATE swarm::provenance nlohmann_json::nlohmann_json swarm::warnings)

add_executable(sim_world main.cpp)
target_link_libraries(sim_world PRIVATE sim_world_node swarm::process swarm::warnings)
