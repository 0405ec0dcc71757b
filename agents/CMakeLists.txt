add_library(agent_node STATIC agent_node.cpp)
target_include_directories(agent_node PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(agent_node PUBLIC swarm::dds swarm::agent_cycle swarm::scenario swarm::link_faults swarm::pacing PRIVATE swarm::warnings)

add_executable(agent main.cpp)
target_link_libraries(agent PRIVATE agent_node swarm::process swarm::warnings)
