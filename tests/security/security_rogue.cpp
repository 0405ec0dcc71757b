// security_rogue: what an attacker on the swarm's DDS domain would try, for
// tests/integration/test_security.cpp. One DDS participant built like every
// process's (dds::Participant, the common --domain/--transport/--security
// flags), with or without someone's credentials. Prints one result line.
//
//   security_rogue listen  --seconds S              states received, writers matched
//   security_rogue command --vehicle V --partition P [--switch-to Q] [--batch] --seconds S
//       commands for vehicle V from a writer in partition P (after 1 s moved to
//       partition Q by a QoS change, the way around a check made only at creation;
//       --batch: as CommandBatch samples on swarm/command_batch)
//   security_rogue goal --x X --y Y --revision R --seconds S
//
// Exit code 0 when it ran (the line says what happened), 3 when the writer
// was refused (access control), 2 usage, 1 other failure.
#include <chrono>
#include <cstdio>
#include <thread>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "dds/participant.hpp"
#include "process/process_support.hpp"
#include "swarm_msgs/swarmPubSubTypes.h"
#include "swarm_msgs/topics.hpp"

namespace {
using Clock = std::chrono::steady_clock;
bool elapsed(Clock::time_point start, double s) { return std::chrono::duration<double>(Clock::now() - start).count() >= s; }
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"security_rogue: an attacker's participant on the swarm's domain (tests)"};
  swarm::process::CommonFlags common;
  swarm::process::add_common_flags(app, common);
  double seconds = 5;
  app.add_option("--seconds", seconds, "how long to try")->check(CLI::PositiveNumber);
  auto* listen = app.add_subcommand("listen", "read the swarm's states");
  auto* command = app.add_subcommand("command", "publish commands for a vehicle");
  std::uint32_t vehicle = 1;
  std::string partition, switch_to;
  command->add_option("--vehicle", vehicle)->required();
  command->add_option("--partition", partition)->required();
  command->add_option("--switch-to", switch_to);
  bool batch = false;
  command->add_flag("--batch", batch, "as CommandBatch samples on swarm/command_batch (an agent process of several vehicles)");
  auto* goal = app.add_subcommand("goal", "publish a goal");
  double gx = 0, gy = 0;
  std::uint64_t revision = 1000;
  goal->add_option("--x", gx)->required();
  goal->add_option("--y", gy)->required();
  goal->add_option("--revision", revision);
  for (auto* s : {listen, command, goal}) s->fallthrough();
  app.require_subcommand(1, 1);
  if (const auto exit_code = swarm::process::parse_command_line(app, argc, argv)) return *exit_code;
  swarm::process::setup_logging("rogue", common.log_level);
  return swarm::process::run_guarded([&]() -> int {
    swarm::dds::Participant participant(swarm::process::participant_options(common, "rogue"));
    const auto start = Clock::now();
    if (listen->parsed()) {
      std::atomic<int> states{0};
      swarm::dds::Reader<swarm::msg::SwarmState, swarm::msg::SwarmStatePubSubType> reader(
          participant, swarm::msg::kTopicSwarmState, swarm::msg::kQosStreamReader,
          [&states](const swarm::msg::SwarmState&, const auto&) { states.fetch_add(1); });
      int matched = 0;
      while (!elapsed(start, seconds)) {
        matched = std::max(matched, reader.matched());
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
      std::printf("listen: %d states received, %d writers matched\n", states.load(), matched);
      return 0;
    }
    using CommandWriter = swarm::dds::Writer<swarm::msg::ControlCommand, swarm::msg::ControlCommandPubSubType>;
    using GoalWriter = swarm::dds::Writer<swarm::msg::Goal, swarm::msg::GoalPubSubType>;
    using BatchWriter = swarm::dds::Writer<swarm::msg::CommandBatch, swarm::msg::CommandBatchPubSubType>;
    std::unique_ptr<CommandWriter> cw;
    std::unique_ptr<BatchWriter> bw;
    std::unique_ptr<GoalWriter> gw;
    try {
      if (command->parsed() && batch)
        bw = std::make_unique<BatchWriter>(participant, swarm::msg::kTopicCommandBatch, swarm::msg::kQosStreamWriter,
                                           std::vector<std::string>{partition});
      else if (command->parsed())
        cw = std::make_unique<CommandWriter>(participant, swarm::msg::kTopicCommand, swarm::msg::kQosStreamWriter, partition);
      else
        gw = std::make_unique<GoalWriter>(participant, swarm::msg::kTopicGoal, swarm::msg::kQosMissionWriter);
    } catch (const swarm::dds::DdsError& e) {
      std::printf("refused: %s\n", e.what());
      return 3;
    }
    int sent = 0, matched = 0;
    bool switched = false;
    Clock::time_point switched_at;
    while (switched ? !elapsed(switched_at, seconds) : !elapsed(start, 60.0)) {
      if (cw) {
        // Switch once the writer matched a reader in its own partition (the
        // simulator's), or after 60 s anyway; then go on for --seconds.
        if (!switch_to.empty() && !switched && (cw->matched() > 0 || elapsed(start, 59.0))) {
          std::printf("matched before the switch: %d readers after %.1f s\n", cw->matched(),
                      std::chrono::duration<double>(Clock::now() - start).count());
          switched_at = Clock::now();
          // The publisher's partition is mutable QoS: does anyone check it again?
          switched = true;
          for (auto* p : participant.partition_publishers()) {
            swarm::dds::fdds::PublisherQos qos = p->get_qos();
            qos.partition().clear();
            qos.partition().push_back(switch_to.c_str());
            const bool ok = p->set_qos(qos) == swarm::dds::ReturnCode::RETCODE_OK;
            std::printf("partition %s -> %s: %s\n", partition.c_str(), switch_to.c_str(), ok ? "accepted" : "refused");
          }
        }
        if (switch_to.empty() && !switched) {
          switched = true;  // no switch: --seconds from the start
          switched_at = start;
        }
        swarm::msg::ControlCommand c;
        c.vehicle_id(vehicle);
        c.sequence_number(static_cast<std::uint64_t>(sent) + 1);
        c.state_tick(std::uint64_t{1} << 62);  // "newest" forever: would shadow the real agent's commands
        c.thrust(0.0);                         // and drop the vehicle
        if (cw->write(c)) ++sent;
        matched = std::max(matched, cw->matched());
      } else if (bw) {
        swarm::msg::ControlCommand c;
        c.vehicle_id(vehicle);
        c.sequence_number(static_cast<std::uint64_t>(sent) + 1);
        c.state_tick(std::uint64_t{1} << 62);
        c.thrust(0.0);
        swarm::msg::CommandBatch b;
        b.commands({c});
        if (bw->write(b)) ++sent;
        matched = std::max(matched, bw->matched());
        if (!switched) {
          switched = true;
          switched_at = start;
        }
      } else {
        swarm::msg::Goal g;
        g.revision(revision);
        g.x(gx);
        g.y(gy);
        g.active(true);
        if (gw->write(g)) ++sent;
        matched = std::max(matched, gw->matched());
        if (!switched) {
          switched = true;
          switched_at = start;
        }
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    std::printf("%s: %d samples written, %d readers matched%s\n", cw ? "command" : bw ? "command batch" : "goal", sent, matched,
                cw && switched ? (", " + std::to_string(cw->matched()) + " at the end").c_str() : "");
    std::fflush(stdout);
    return 0;
  });
}
