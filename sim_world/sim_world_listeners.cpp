// SimWorldNode's DDS listener callbacks: commands (from each vehicle's command
// topic, or a grouped process's batch) into the inbox, command
// writers and recorders into the lockstep barrier. They run on Fast DDS
// receive threads and take mutex_; in lockstep the one that takes a tick's
// last answer advances the tick itself (advance_from_listener_locked).
#include <spdlog/spdlog.h>

#include "dds/translators.hpp"
#include "sim_world/sim_world_node.hpp"
#include "swarm_msgs/topics.hpp"

namespace swarm {
namespace {

ReceivedCommand from_msg(const msg::ControlCommand& c) {
  return {c.vehicle_id(), c.sequence_number(), c.state_tick(), c.state_wall_stamp_ns(), c.not_commanding(),
          dds::from_msg(c)};
}

}  // namespace

void SimWorldNode::on_command(const msg::ControlCommand& c, const dds::fdds::InstanceHandle_t& writer,
                              VehicleId topic_vehicle) {
  const std::int64_t now = dds::wall_clock_ns();
  bool wake;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++stats_.command_samples_single;
    command_topic_of_[writer] = topic_vehicle;  // a sample may come before its writer's match callback
    wake = accept_command_locked(c, senders_.sender(writer, false, partitions_), now) && !advance_from_listener_locked();
  }
  publish_pending_mission();
  if (wake) commands_cv_.notify_all();
}

void SimWorldNode::on_command_batch(const msg::CommandBatch& batch, const dds::fdds::InstanceHandle_t& writer) {
  const std::int64_t now = dds::wall_clock_ns();
  bool wake = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++stats_.command_samples_batch;
    const CommandSender& w = senders_.sender(writer, true, partitions_);
    for (const auto& c : batch.commands()) wake = accept_command_locked(c, w, now) || wake;
    wake = wake && !advance_from_listener_locked();
  }
  publish_pending_mission();
  if (wake) commands_cv_.notify_all();  // once per batch
}

bool SimWorldNode::accept_command_locked(const msg::ControlCommand& sample, const CommandSender& sender,
                                         std::int64_t now) {
  const ReceivedCommand c = from_msg(sample);
  switch (inbox_.admit(c, sender)) {
    case CommandInbox::Admission::kForeign:
      if (inbox_.refused_foreign() == 1)
        spdlog::warn("refusing a command for vehicle {} from a writer neither on {} nor in partition {}{} of {} "
                     "(further ones are counted in the stats)", c.vehicle, msg::vehicle_command_topic(c.vehicle),
                     msg::kCommandPartitionPrefix, c.vehicle, msg::kTopicCommandBatch);
      return false;
    case CommandInbox::Admission::kNonFinite:
      if (inbox_.refused_non_finite(c.vehicle) == 1)
        spdlog::warn("vehicle {}: refusing a command with a non-finite input (further ones are counted in the stats)",
                     c.vehicle);
      return false;
    case CommandInbox::Admission::kAccepted:
      break;
    default:
      return false;
  }
  if (barrier_.rejoins(c.vehicle, c.state_tick)) {
    spdlog::info("agent {} answered again: rejoined", c.vehicle);
    publish_agent_event(msg::EVENT_AGENT_JOINED, c.vehicle, c.state_tick);
  }
  if (c.state_wall_stamp_ns > 0) stats_.add_latency_ms(static_cast<double>(now - c.state_wall_stamp_ns) * 1e-6);
  // Lockstep: wake the tick thread once per tick, when the last awaited
  // answer arrives, not once per command (each wake-up is a hand-off).
  return options_.clock == ClockMode::kLockstep &&
         barrier_.count_agent_answer(c.vehicle, c.state_tick, current_tick_.load());
}

std::optional<std::vector<VehicleId>> SimWorldNode::partition_vehicles(const dds::fdds::InstanceHandle_t& writer) const {
  if (const auto topic = command_topic_of_.find(writer); topic != command_topic_of_.end())
    return std::vector<VehicleId>{topic->second};
  const auto partitions = participant_->writer_partitions(writer);
  if (!partitions) return std::nullopt;
  std::vector<VehicleId> vehicles;
  for (const auto& p : *partitions)
    if (const VehicleId v = msg::vehicle_of_command_partition(p)) vehicles.push_back(v);
  return vehicles;
}

void SimWorldNode::on_command_writer(const dds::fdds::InstanceHandle_t& writer, bool alive, VehicleId topic_vehicle) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (topic_vehicle != 0) command_topic_of_[writer] = topic_vehicle;
    senders_.set_alive(writer, alive, topic_vehicle == 0);
    agent_processes_.store(static_cast<int>(senders_.alive()));
  }
  commands_cv_.notify_all();
}

void SimWorldNode::refresh_live_writers_locked() {
  barrier_.clear_live_writers();
  for (const VehicleId id : senders_.live_vehicles(partitions_)) barrier_.mark_live_writer(id);
}

void SimWorldNode::on_recorder_ack(const msg::RecorderAck& a, const dds::fdds::InstanceHandle_t& recorder) {
  if (a.world_epoch() != epoch_) return;  // meant for an earlier simulator
  bool stepped = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto acked = barrier_.recorder_acked(recorder, a.tick(), current_tick_.load());
    if (acked.rejoined) spdlog::info("a recorder acknowledged again: waiting for it from tick {} on", a.tick());
    // Only if the tick may have waited for this recorder (it lags the window
    // rarely; within the window an ack changes nothing): advance here, or
    // wake the tick thread.
    if (!acked.unblocked) return;
    stepped = advance_from_listener_locked();
  }
  publish_pending_mission();
  if (stepped) return;
  commands_cv_.notify_all();
}

void SimWorldNode::on_recorder_writer(const dds::fdds::InstanceHandle_t& recorder, bool alive) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    // A new (or revived) recorder is waited for from the current tick on; one
    // that left or lost liveliness (killed, stopped) no longer holds the run.
    // Logged: a recorder that silently leaves the lockstep set is otherwise
    // visible only as holes in its record.
    if (alive) {
      if (barrier_.recorder_joined(recorder, current_tick_.load()))
        spdlog::info("a recorder joined at tick {}: waiting for its acknowledgements", current_tick_.load());
    } else if (barrier_.recorder_left(recorder)) {
      spdlog::info("a recorder left or lost liveliness at tick {}: no longer waited for", current_tick_.load());
    }
  }
  commands_cv_.notify_all();
}

}  // namespace swarm
