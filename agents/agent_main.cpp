#include "agents/agent_main.hpp"

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "agents/agent_node.hpp"
#include "process/process_support.hpp"
#include "process/realtime.hpp"

namespace swarm {

int agent_main(int argc, char** argv, const LawFactory& make_law, const std::string& description) {
  CLI::App app{!description.empty() ? description :
               "agent: runs the scenario's control law (controller.law, docs/laws.md) for a vehicle. Each cycle it takes "
               "the latest view of its vehicle (swarm/vehicle_<id>/view: its own state and the neighbours its law "
               "needs), computes the law's force (the paper's: the potential field, eq. 26), nested-saturation pitch "
               "and roll (49), (57) and PD altitude and yaw (27), (28), and publishes the command on "
               "swarm/vehicle_<id>/command (several vehicles per process: one CommandBatch per tick)."};
  std::string scenario_path, id_text;
  unsigned id = 0;
  swarm::AgentOptions options;
  swarm::process::CommonFlags common;
  swarm::process::RealtimeFlags realtime;
  app.add_option("scenario", scenario_path, "scenario YAML file (controller parameters, world limits, vehicle ids)")->required();
  auto* id_opt = app.add_option("--id", id, "the vehicle this agent flies")->check(CLI::PositiveNumber);
  app.add_option("--ids", id_text, "host several agents in this process, e.g. 1-25 or 1,3,5-7")->excludes(id_opt);
  app.add_option("--rate", options.rate_hz, "control rate, Hz (default: the scenario's agent.rate_hz)")->check(CLI::PositiveNumber);
  app.add_option("--input-timeout", options.input_timeout_s, "s; older swarm state stops commanding (default: scenario)")->check(CLI::PositiveNumber);
  app.add_option("--duration", options.duration_s, "stop after this many simulated seconds; 0 = until Ctrl-C")->check(CLI::NonNegativeNumber)->capture_default_str();
  std::string sync = "state";
  app.add_option("--sync", sync, "realtime: state = run each cycle as the state arrives (lowest latency; the "
                 "deadline timer is the watchdog); timer = absolute-deadline timer only")
      ->check(CLI::IsMember({"state", "timer"}))->capture_default_str();
  std::string network_faults;
  app.add_option("--network-faults", network_faults,
                 "realtime: per-link faults on the neighbours' states as they arrive, e.g. delay=50,drop=0.2,seed=1 "
                 "(from=IDS: only those senders; own state is onboard and never faulted; lockstep: give the spec to "
                 "sim_world --state-faults instead)");
  app.add_option("--status-every", options.status_every, "publish agent status every n-th cycle (0 = never)")->check(CLI::NonNegativeNumber)->capture_default_str();
  swarm::process::add_common_flags(app, common);
  swarm::process::add_realtime_flags(app, realtime);
  if (const auto exit_code = swarm::process::parse_command_line(app, argc, argv)) return *exit_code;
  using swarm::process::ExitCode;
  options.sync_to_state = sync == "state";
  try {
    options.network_faults = swarm::LinkFaultSpec::parse(network_faults);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "agent: --network-faults: %s\n", e.what());
    return swarm::process::code(ExitCode::kUsage);
  }
  std::string name;
  try {
    options.ids = !id_text.empty() ? swarm::parse_id_list(id_text) : std::vector<swarm::VehicleId>{};
    if (id > 0) options.ids = {id};
  } catch (const std::exception& e) {
    std::fprintf(stderr, "agent: %s\n", e.what());
    return swarm::process::code(ExitCode::kUsage);
  }
  if (options.ids.empty()) {
    std::fprintf(stderr, "agent: give --id N or --ids LIST (see --help)\n");
    return swarm::process::code(ExitCode::kUsage);
  }
  name = options.ids.size() == 1 ? "agent-" + std::to_string(options.ids.front())
                                 : "agents-" + std::to_string(options.ids.front()) + "-" + std::to_string(options.ids.back());
  swarm::process::setup_logging(name, common.log_level);
  return swarm::process::run_guarded([&] {
    const swarm::Scenario scenario = swarm::process::load_scenario_for_dds(scenario_path);
    if (const std::string problem = scenario.unknown_vehicle(options.ids); !problem.empty())
      throw swarm::process::UsageError(problem);
    // Before the participant: its threads inherit the policy and the affinity.
    if (const auto applied = swarm::process::apply_realtime(realtime); !applied.empty()) spdlog::info("real-time: {}", applied);
    auto dds_options = swarm::process::participant_options(common, name);
    dds_options.role = swarm::dds::DiscoveryRole::kLeaf;  // finds sim_world and the stations, never another agent
    auto& stop = swarm::process::install_stop_handlers();
    swarm::AgentNode node(scenario, options, dds_options, make_law ? make_law(scenario) : nullptr);
    return node.run(stop);
  });
}

}  // namespace swarm
