// sim_world: integrates every vehicle of a scenario and publishes their states over DDS.
#include <iostream>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "process/process_support.hpp"
#include "process/realtime.hpp"
#include "sim_world/sim_world_node.hpp"

namespace {

// --check, --print-ids, --print-duration: the scenario loaded and validated as
// a run loads it, nothing started. A bad file is its one-line message and exit 2.
int check_scenario(const std::string& path, bool print_ids, bool print_duration) {
  using swarm::process::code;
  using swarm::process::ExitCode;
  try {
    const swarm::Scenario scenario = swarm::process::load_scenario_for_dds(path);
    if (print_ids)
      for (const swarm::VehicleId id : scenario.vehicle_ids()) std::cout << id << "\n";
    if (print_duration) std::cout << scenario.run.duration_s << "\n";
    if (!print_ids && !print_duration) std::cout << swarm::scenario_summary(scenario);
    return code(ExitCode::kOk);
  } catch (const swarm::ScenarioError& e) {
    std::cerr << e.what() << "\n";
    return code(ExitCode::kUsage);
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"sim_world: the world simulator. Integrates every vehicle's quadrotor dynamics (eqs. 2-7, RK4) at the "
               "physics rate, publishes swarm/state at the state rate, applies each vehicle's latest command from "
               "swarm/command, partition vehicle_<id> (zero-order hold, failsafe on timeout) and reports collisions."};
  std::string scenario_path;
  std::string clock = "realtime";
  swarm::SimOptions options;
  swarm::process::CommonFlags common;
  swarm::process::RealtimeFlags realtime;
  app.add_option("scenario", scenario_path, "scenario YAML file (e.g. deploy/scenarios/paper_delta.yaml)")->required();
  app.add_option("--clock", clock,
                 "realtime: paced to the wall clock; lockstep: tick k advances only when every live agent's command "
                 "for tick k arrived (deterministic, as fast as the machine allows)")
      ->check(CLI::IsMember({"realtime", "lockstep"}))->capture_default_str();
  app.add_option("--duration", options.duration_s, "simulated seconds to run; 0 = until Ctrl-C")->check(CLI::NonNegativeNumber)->capture_default_str();
  app.add_option("--start-timeout", options.start_timeout_s, "wall seconds to wait for all agents before tick 0")->check(CLI::NonNegativeNumber)->capture_default_str();
  app.add_option("--min-state-readers", options.min_state_readers, "also wait for this many state readers (agent processes, each reading its vehicles' views, + readers of swarm/state and swarm/state_batch)")->check(CLI::NonNegativeNumber)->capture_default_str();
  app.add_option("--answer-timeout", options.answer_timeout_s, "lockstep: wall seconds an agent may take to answer a tick before it is declared lost")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--retransmit", options.retransmit_s,
                 "lockstep: wall seconds between resends of a tick's views to the vehicles whose answers are missing (lost samples)")
      ->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--realtime-factor", options.realtime_factor, "realtime: simulated seconds per wall second")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--progress", options.progress_interval_s, "simulated seconds between progress lines")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--stats", options.stats_path, "write run statistics (rates, latency percentiles) to this JSON file");
  std::string state_faults, command_faults;
  app.add_option("--state-faults", state_faults,
                 "lockstep: latency and loss in simulated time on the neighbour states each agent receives (per link j -> i; "
                 "its own state is onboard, never faulted), e.g. "
                 "delay=50,jitter=10,drop=0.2,burst=200@0.05,seed=1,vehicles=2,3 (ms, ms, probability, mean burst "
                 "ms@fraction of time, seed, the vehicles whose links it faults; see docs/robustness.md). "
                 "--faults is the on-the-wire layer instead");
  app.add_option("--command-faults", command_faults,
                 "lockstep: the same on the commands each agent answers (a delayed command takes effect later, a "
                 "lost one leaves the previous one held)");
  bool check = false, print_ids = false, print_duration = false;
  app.add_flag("--check", check,
               "validate the scenario and print a summary of it (vehicles, formation, obstacles, timeline, duration), "
               "starting nothing; exit 0, or its one-line error and exit 2 (docs/scenarios.md)");
  app.add_flag("--print-ids", print_ids, "as --check, but print only the vehicle ids, one per line (for launch scripts)");
  app.add_flag("--print-duration", print_duration, "as --check, but print only run.duration_s (for launch scripts)");
  swarm::process::add_common_flags(app, common);
  swarm::process::add_realtime_flags(app, realtime);
  if (const auto exit_code = swarm::process::parse_command_line(app, argc, argv)) return *exit_code;
  if (check || print_ids || print_duration) return check_scenario(scenario_path, print_ids, print_duration);
  using swarm::process::code;
  using swarm::process::ExitCode;
  swarm::process::setup_logging("sim_world", common.log_level);
  options.clock = clock == "lockstep" ? swarm::ClockMode::kLockstep : swarm::ClockMode::kRealtime;
  try {
    options.state_faults = swarm::LinkFaultSpec::parse(state_faults);
    options.command_faults = swarm::LinkFaultSpec::parse(command_faults);
  } catch (const std::invalid_argument& e) {
    std::cerr << "sim_world: " << e.what() << "\n";
    return code(ExitCode::kUsage);
  }
  if (options.clock != swarm::ClockMode::kLockstep && (!state_faults.empty() || !command_faults.empty())) {
    std::cerr << "sim_world: --state-faults and --command-faults act in simulated time and need --clock lockstep "
                 "(realtime: --faults on the sending process)\n";
    return code(ExitCode::kUsage);
  }
  return swarm::process::run_guarded([&] {
    const swarm::Scenario scenario = swarm::process::load_scenario_for_dds(scenario_path);
    // Before the participant: its threads inherit the policy and the affinity.
    if (const auto applied = swarm::process::apply_realtime(realtime); !applied.empty()) spdlog::info("real-time: {}", applied);
    auto dds_options = swarm::process::participant_options(common, "sim_world");
    dds_options.role = swarm::dds::DiscoveryRole::kSimWorld;  // the hub every agent announces itself to
    auto& stop = swarm::process::install_stop_handlers();
    swarm::SimWorldNode node(scenario, options, dds_options);
    return code(node.run(stop) ? ExitCode::kOk : ExitCode::kInterrupted);
  });
}
