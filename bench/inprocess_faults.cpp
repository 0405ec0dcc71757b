// inprocess_faults: one run of a scenario in one process with the
// simulated-time fault model (core/link_faults.hpp), the same trajectory a
// lockstep run of sim_world --state-faults/--command-faults and the agent
// processes gives (tests/integration/test_simulated_faults.cpp), in a fraction
// of the time. Writes the summary.json keys deploy/robustness_sweep.sh reads.
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>

#include <CLI/CLI.hpp>

#include "core/inprocess_run.hpp"
#include "core/link_faults.hpp"
#include "core/scenario.hpp"
#include "process/exit_code.hpp"

int main(int argc, char** argv) {
  CLI::App app{"inprocess_faults: fly a scenario in one process with latency and loss in simulated time (the model "
               "sim_world applies in lockstep) and write a summary JSON"};
  std::string scenario_path, state_faults, command_faults, summary_path;
  double duration = -1;
  app.add_option("scenario", scenario_path, "scenario YAML file")->required();
  app.add_option("--duration", duration, "simulated seconds (default: the scenario's run.duration_s)")->check(CLI::NonNegativeNumber);
  app.add_option("--state-faults", state_faults, "spec on the states each agent receives (see sim_world --help)");
  app.add_option("--command-faults", command_faults, "spec on the commands each agent answers");
  app.add_option("--summary", summary_path, "write the summary JSON here (default: standard output)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  swarm::InProcessOptions opt;
  opt.duration_s = duration;
  opt.record_every_ticks = 0;
  try {
    opt.state_faults = swarm::LinkFaultSpec::parse(state_faults);
    opt.command_faults = swarm::LinkFaultSpec::parse(command_faults);
  } catch (const std::invalid_argument& e) {
    std::cerr << "inprocess_faults: " << e.what() << "\n";
    return swarm::process::code(swarm::process::ExitCode::kUsage);
  }
  try {
    const swarm::Scenario sc = swarm::load_scenario(scenario_path);
    const auto start = std::chrono::steady_clock::now();
    const swarm::RunResult r = swarm::run_in_process(sc, opt);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    int collisions = 0, failsafe = 0;
    for (const auto& e : r.events) {
      collisions += e.kind == swarm::WorldEventKind::kCollisionVehicles || e.kind == swarm::WorldEventKind::kCollisionObstacle ||
                    e.kind == swarm::WorldEventKind::kGroundImpact;
      failsafe += e.kind == swarm::WorldEventKind::kFailsafeEnter;
    }
    auto num = [](double v) { return std::isfinite(v) ? std::to_string(v) : std::string("null"); };
    std::ofstream file;
    if (!summary_path.empty()) {
      file.open(summary_path);
      if (!file) {
        std::cerr << "inprocess_faults: cannot write " << summary_path << "\n";
        return 1;
      }
    }
    std::ostream& o = summary_path.empty() ? std::cout : file;
    const auto c = r.link_faults;
    o << "{\n  \"scenario\": \"" << sc.name << "\",\n  \"clock\": \"in-process (lockstep model)\",\n"
      << "  \"sim_time_s\": " << static_cast<double>(r.ticks) * sc.world.tick_period() << ",\n"
      << "  \"wall_time_s\": " << wall << ",\n"
      << "  \"settled\": " << (r.settled ? "true" : "false") << ",\n"
      << "  \"settle_time_0.05_s\": " << num(r.settle.settle_time(1)) << ",\n"
      << "  \"max_pair_error_m\": " << num(r.final_metrics.max_error) << ",\n"
      << "  \"goal_error_m\": " << num(r.final_metrics.goal_error) << ",\n"
      << "  \"min_pair_separation_m\": " << num(r.min_separation) << ",\n"
      << "  \"collisions\": " << collisions << ",\n  \"failsafe_events\": " << failsafe << ",\n"
      << "  \"simulated_faults\": {\"states_lost\": " << c.states_lost << ", \"commands_sent\": " << c.commands_sent
      << ", \"commands_lost\": " << c.commands_lost << ", \"commands_applied\": " << c.commands_applied
      << ", \"answers_not_commanding\": " << c.answers_not_commanding << "}\n}\n";
    return 0;
  } catch (const swarm::ScenarioError& e) {
    std::cerr << "bad scenario: " << e.what() << "\n";
    return swarm::process::code(swarm::process::ExitCode::kUsage);
  } catch (const std::exception& e) {
    std::cerr << "inprocess_faults: " << e.what() << "\n";
    return 1;
  }
}
