// security_rogue: what an attacker on the swarm's DDS domain would try, for
// tests/security/test_security.cpp. One DDS participant built like every
// process's (dds::Participant, the common --domain/--transport/--security
// flags), with or without someone's credentials. Prints one result line.
//
//   security_rogue listen [--view-of V] --seconds S
//       swarm/state (or vehicle V's view) samples received, writers matched
//   security_rogue command --vehicle V [--topic-of W] [--partition P] [--switch-to Q] --seconds S
//       commands for vehicle V on vehicle W's command topic (default V's,
//       swarm/vehicle_<W>/command), from a writer in partition P (default
//       none); --switch-to: once matched, its publisher moved to partition Q
//       by a QoS change (partitions are mutable; topics are not)
//   security_rogue command --batch --vehicle V [--partition P] --seconds S
//       the same as CommandBatch samples on swarm/command_batch, the writer
//       in partition P (default vehicle_<V>)
//   security_rogue goal --x X --y Y --revision R --seconds S
//
// Exit code 0 when it ran (the line says what happened), 3 when the writer
// was refused (access control), 2 usage, 1 other failure.
#include <atomic>
#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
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
  std::uint32_t view_of = 0;
  listen->add_option("--view-of", view_of, "read this vehicle's view topic instead of swarm/state");
  auto* command = app.add_subcommand("command", "publish commands for a vehicle");
  std::uint32_t vehicle = 1, topic_of = 0;
  std::string partition, switch_to;
  command->add_option("--vehicle", vehicle, "the vehicle_id of the samples")->required();
  command->add_option("--topic-of", topic_of, "write on this vehicle's command topic (default: --vehicle's)");
  command->add_option("--partition", partition, "the writer's partition (default: none; --batch: vehicle_<V>)");
  command->add_option("--switch-to", switch_to, "once matched, move the writer's publisher to this partition");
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
      std::atomic<int> received{0};
      const auto count = [&received](const auto&, const auto&) { received.fetch_add(1); };
      using StateReader = swarm::dds::Reader<swarm::msg::SwarmState, swarm::msg::SwarmStatePubSubType>;
      using ViewReader = swarm::dds::Reader<swarm::msg::VehicleView, swarm::msg::VehicleViewPubSubType>;
      std::unique_ptr<StateReader> states;
      std::unique_ptr<ViewReader> views;
      try {
        if (view_of != 0)
          views = std::make_unique<ViewReader>(participant, swarm::msg::vehicle_view_topic(view_of),
                                               swarm::msg::kQosVehicleReader, count);
        else
          states = std::make_unique<StateReader>(participant, swarm::msg::kTopicSwarmState, swarm::msg::kQosStreamReader, count);
      } catch (const swarm::dds::DdsError& e) {
        std::printf("refused: %s\n", e.what());
        return 3;
      }
      int matched = 0;
      while (!elapsed(start, seconds)) {
        matched = std::max(matched, views ? views->matched() : states->matched());
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
      std::printf("listen: %d %s received, %d writers matched\n", received.load(), views ? "views" : "states", matched);
      return 0;
    }
    using GoalWriter = swarm::dds::Writer<swarm::msg::Goal, swarm::msg::GoalPubSubType>;
    using BatchWriter = swarm::dds::Writer<swarm::msg::CommandBatch, swarm::msg::CommandBatchPubSubType>;
    // The command writer is a raw DataWriter: its publisher's QoS is what --switch-to changes.
    swarm::dds::fdds::DataWriter* cw = nullptr;
    std::unique_ptr<BatchWriter> bw;
    std::unique_ptr<GoalWriter> gw;
    const std::string command_topic = swarm::msg::vehicle_command_topic(topic_of != 0 ? topic_of : vehicle);
    try {
      if (command->parsed() && batch)
        bw = std::make_unique<BatchWriter>(participant, swarm::msg::kTopicCommandBatch, swarm::msg::kQosVehicleWriter,
                                           std::vector<std::string>{partition.empty() ? swarm::msg::command_partition(vehicle)
                                                                                      : partition});
      else if (command->parsed())
        cw = participant.create_writer(participant.topic<swarm::msg::ControlCommandPubSubType>(command_topic),
                                       swarm::msg::kQosVehicleWriter, nullptr, partition);
      else
        gw = std::make_unique<GoalWriter>(participant, swarm::msg::kTopicGoal, swarm::msg::kQosMissionWriter);
    } catch (const swarm::dds::DdsError& e) {
      std::printf("refused: %s\n", e.what());
      return 3;
    }
    const auto command_readers = [&cw] {
      swarm::dds::fdds::PublicationMatchedStatus status;
      cw->get_publication_matched_status(status);
      return status.current_count;
    };
    int sent = 0, matched = 0;
    bool switched = false;
    Clock::time_point switched_at;
    std::optional<Clock::time_point> matched_at;
    while (switched ? !elapsed(switched_at, seconds) : !elapsed(start, 60.0)) {
      if (cw) {
        // Switch 1 s after the writer matched a reader (the simulator's: its
        // samples reach it first), or after 60 s anyway; then go on for --seconds.
        if (command_readers() > 0 && !matched_at) matched_at = Clock::now();
        if (!switch_to.empty() && !switched && ((matched_at && elapsed(*matched_at, 1.0)) || elapsed(start, 59.0))) {
          std::printf("matched before the switch: %d readers after %.1f s\n", command_readers(),
                      std::chrono::duration<double>(Clock::now() - start).count());
          switched_at = Clock::now();
          switched = true;
          // The publisher's partition is mutable QoS: does anyone refuse it, and what then?
          auto* publisher = const_cast<swarm::dds::fdds::Publisher*>(cw->get_publisher());  // ours; Fast DDS hands it out const
          swarm::dds::fdds::PublisherQos qos = publisher->get_qos();
          qos.partition().clear();
          qos.partition().push_back(switch_to.c_str());
          const bool ok = publisher->set_qos(qos) == swarm::dds::ReturnCode::RETCODE_OK;
          std::printf("partition %s -> %s: %s\n", partition.empty() ? "(none)" : partition.c_str(), switch_to.c_str(),
                      ok ? "accepted" : "refused");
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
        if (cw->write(&c)) ++sent;
        matched = std::max(matched, command_readers());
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
                cw ? (", " + std::to_string(command_readers()) + " at the end").c_str() : "");
    std::fflush(stdout);
    if (cw) participant.delete_writer(cw);
    return 0;
  });
}
