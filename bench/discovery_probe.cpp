// discovery_probe: one DDS participant with one writer and one reader on a
// probe topic, configured exactly as the swarm's processes (dds::Participant:
// --transport, --peers, --discovery-server, and --role: the discovery role of
// the simulator, a ground station or an agent, or open). It prints one line
// when its reader has matched the writers of --expect participants (itself
// included) and its writer their readers, then stays until SIGINT/SIGTERM so
// that the others can finish; at exit its participant logs whom it
// discovered. deploy/measure_discovery.sh runs N of them: a full mesh (every
// probe --role open, --expect N) or the swarm's star (one --role sim_world
// --expect N, N-1 --role leaf --expect 2: a leaf matches the hub and itself).
//
//   discovery_probe --expect 30 --transport lan [--discovery-server 10.0.0.1:11811]
//   -> "matched 30 of 30 after 812.4 ms"
#include <chrono>
#include <cstdio>
#include <thread>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "dds/participant.hpp"
#include "process/process_support.hpp"
#include "swarm_msgs/swarmPubSubTypes.h"
#include "swarm_msgs/topics.hpp"

int main(int argc, char** argv) {
  CLI::App app{"discovery_probe: time until every participant of a probe swarm matched"};
  swarm::process::CommonFlags common;
  int expect = 2;
  double timeout_s = 120;
  app.add_option("--expect", expect, "participants in the probe swarm, this one included")->check(CLI::Range(1, 1000));
  app.add_option("--timeout", timeout_s, "wall seconds before giving up (exit 1)")->check(CLI::PositiveNumber);
  std::string role = "open";
  app.add_option("--role", role, "discovery role (dds/participant.hpp DiscoveryRole): open, sim_world, station, leaf, client")
      ->check(CLI::IsMember({"open", "sim_world", "station", "leaf", "client"}))->capture_default_str();
  swarm::process::add_common_flags(app, common);
  if (const auto exit_code = swarm::process::parse_command_line(app, argc, argv)) return *exit_code;
  swarm::process::setup_logging("discovery_probe", common.log_level);
  return swarm::process::run_guarded([&] {
    auto& stop = swarm::process::install_stop_handlers();
    const auto start = std::chrono::steady_clock::now();
    auto options = swarm::process::participant_options(common, "discovery_probe");
    options.role = swarm::dds::parse_discovery_role(role);
    swarm::dds::Participant participant(options);
    using Status = swarm::msg::AgentStatus;
    swarm::dds::Writer<Status, swarm::msg::AgentStatusPubSubType> writer(participant, "probe/discovery",
                                                                           swarm::msg::kQosStreamWriter);
    swarm::dds::Reader<Status, swarm::msg::AgentStatusPubSubType> reader(
        participant, "probe/discovery", swarm::msg::kQosStreamReader, [](const Status&, const auto&) {});
    bool reported = false;
    while (!stop.load()) {
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (!reported && reader.matched() >= expect && writer.matched() >= expect) {
        std::printf("matched %d of %d after %.1f ms\n", reader.matched(), expect, elapsed * 1e3);
        std::fflush(stdout);
        reported = true;
      }
      if (!reported && elapsed > timeout_s) {
        std::printf("timeout: matched %d writers, %d readers of %d after %.0f s\n", reader.matched(), writer.matched(),
                    expect, elapsed);
        return 1;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(reported ? 100 : 5));
    }
    return 0;
  });
}
