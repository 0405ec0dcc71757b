# An agent with its own control law, built against an installed quadswarm
# (docs/extending.md):
#   cmake --install build --prefix /tmp/quadswarm
#   cmake -S examples/my_law -B /tmp/my_law -DCMAKE_PREFIX_PATH=/tmp/quadswarm
#   cmake --build /tmp/my_law
#   deploy/run_swarm.sh deploy/scenarios/paper_delta.yaml --agent-exe /tmp/my_law/my_law_agent
cmake_minimum_required(VERSION 3.22)
project(my_law LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(quadswarm REQUIRED)
add_executable(my_law_agent my_law.cpp)
target_link_libraries(my_law_agent PRIVATE quadswarm::agent_main)
