#pragma once
// The agent executable's main(): its flags (--id/--ids, --rate, --duration,
// the DDS and real-time flags), the scenario, the node and a clean stop on
// SIGINT/SIGTERM. An agent built out of tree with its own law
// (examples/my_law) calls it with a factory and takes every flag the launcher
// passes (deploy/run_swarm.sh --agent-exe).
#include <functional>
#include <memory>
#include <string>

#include "core/control_law.hpp"
#include "core/scenario.hpp"

namespace swarm {

// Builds the law from the loaded scenario; empty: the scenario's controller.law.
using LawFactory = std::function<std::shared_ptr<const ControlLaw>(const Scenario&)>;

// Returns the process's exit code (process/process_support.hpp ExitCode).
int agent_main(int argc, char** argv, const LawFactory& make_law = {}, const std::string& description = {});

}  // namespace swarm
