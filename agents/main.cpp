// agent: formation control for one vehicle (or several with --ids) over DDS,
// flying the scenario's controller.law.
#include "agents/agent_main.hpp"

int main(int argc, char** argv) { return swarm::agent_main(argc, argv); }
