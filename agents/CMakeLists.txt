add_library(agent_node STATIC agent_node.cpp)
target_include_directories(agent_node PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(agent_node PUBLIC swarm::dds swarm::agent_cycle swarm::scenario swarm::link_faults swarm::pacing PRIVATE swarm::warnings)

# The agent's main() as a function, for agents with their own law (agents/agent_main.hpp).
add_library(agent_main STATIC agent_main.cpp)
target_include_directories(agent_main PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(agent_main PUBLIC agent_node swarm::process PRIVATE swarm::warnings)

add_executable(agent main.cpp)
target_link_libraries(agent PRIVATE agent_main swarm::warnings)
