#pragma once
// sim_world's node: adapts DDS to the pure World (core/world.hpp). It owns the
// participant and the two loops (realtime, lockstep): every tick it publishes
// each vehicle's view on that vehicle's topic (sim_world/view_publisher.hpp)
// and the whole swarm on swarm/state (recorders, dashboards), takes every
// vehicle's command from its command topic (or a grouped agent process's
// CommandBatch) into its command inbox, keeps the mission
// (core/mission_keeper.hpp: it mirrors the newest revision on the mission
// topics) and publishes world events. Its policies are parts of their own: the
// command inbox, the lockstep barrier, the realtime pacer, the view publisher
// and the run statistics (sim_world/*.hpp).
#include <atomic>
#include <chrono>
#include <limits>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "core/link_faults.hpp"
#include "core/mission.hpp"
#include "core/mission_keeper.hpp"
#include "core/scenario.hpp"
#include "core/world.hpp"
#include "dds/mission_channel.hpp"
#include "dds/participant.hpp"
#include "process/progress.hpp"
#include "sim_world/command_inbox.hpp"
#include "sim_world/lockstep_barrier.hpp"
#include "sim_world/mission_mirror.hpp"
#include "sim_world/realtime_pacer.hpp"
#include "sim_world/run_stats.hpp"
#include "sim_world/view_publisher.hpp"
#include "swarm_msgs/swarmPubSubTypes.h"

namespace swarm {

enum class ClockMode { kRealtime, kLockstep };

struct SimOptions {
  ClockMode clock = ClockMode::kRealtime;
  double duration_s = 0.0;            // sim s; 0: until stopped
  double start_timeout_s = 30.0;      // wall s to wait for every agent (and readers) before tick 0
  int min_state_readers = 0;          // also wait for this many state readers (state_readers())
  double answer_timeout_s = 10.0;     // lockstep, wall s: a live agent silent this long at a tick is lost
                                      // (a killed agent is noticed sooner, by liveliness: 1 s lease)
  double retransmit_s = 0.05;         // lockstep, wall s: resend the tick's state (best-effort loss)
  double realtime_factor = 1.0;       // realtime: sim seconds per wall second
  double progress_interval_s = 10.0;  // sim s between progress lines
  std::string stats_path;             // if set: JSON with rates and latency at the end
  // Lockstep only: latency and loss in simulated time (core/link_faults.hpp)
  // on the neighbour states each agent receives (per link j -> i; its own
  // state is onboard and never faulted) and on the commands it answers.
  LinkFaultSpec state_faults;
  LinkFaultSpec command_faults;
};

class SimWorldNode {
 public:
  using Clock = std::chrono::steady_clock;
  SimWorldNode(const Scenario& scenario, const SimOptions& options, const dds::ParticipantOptions& dds_options);
  ~SimWorldNode();
  // Runs until the duration elapses or `stop` is set. False: stopped before tick 0.
  bool run(const std::atomic<bool>& stop);

 private:
  bool wait_for_start(const std::atomic<bool>& stop);
  std::vector<VehicleId> vehicles_without_agent();  // no alive command writer (refreshed now)
  // Readers of the states: agent processes (one live command writer each,
  // reading their vehicles' views), dashboards on swarm/state, recorders on
  // swarm/state_batch.
  int state_readers() const { return agent_processes_.load() + state_writer_->matched() + batch_writer_->matched(); }
  // A sample on vehicle `topic_vehicle`'s command topic.
  void on_command(const msg::ControlCommand& command, const dds::fdds::InstanceHandle_t& writer,
                  VehicleId topic_vehicle);
  void on_command_batch(const msg::CommandBatch& batch, const dds::fdds::InstanceHandle_t& writer);
  // One command from `sender` (of a batch or alone) into the inbox; true if
  // it was the tick's last awaited answer (wake the tick thread). mutex_ held.
  bool accept_command_locked(const msg::ControlCommand& command, const CommandSender& sender, std::int64_t now_ns);
  // A command writer matched or lost: of vehicle `topic_vehicle`'s command
  // topic, or (0) a batch writer.
  void on_command_writer(const dds::fdds::InstanceHandle_t& writer, bool alive, VehicleId topic_vehicle);
  // The vehicles `writer` may command: its command topic's vehicle, or those
  // of the command partitions a batch writer publishes in; nullopt while its
  // discovery data is not here.
  std::optional<std::vector<VehicleId>> partition_vehicles(const dds::fdds::InstanceHandle_t& writer) const;
  void refresh_live_writers_locked();     // the barrier's live writers from senders_ (mutex_ held)
  void on_recorder_ack(const msg::RecorderAck& ack, const dds::fdds::InstanceHandle_t& recorder);
  void on_recorder_writer(const dds::fdds::InstanceHandle_t& recorder, bool alive);
  // Every live agent answered this tick and no live recorder lags it by more
  // than msg::kRecorderWindowTicks (mutex_ held).
  bool tick_answered_locked();
  // The tick waited answer_timeout_s: whoever it awaits is declared lost (mutex_ held).
  void declare_lost_locked();
  void wait_for_recorders_at_end();       // every recorder acknowledged every batch (bounded wait)
  void sync_mission();                    // the keeper's tick; a change is staged on the mirror (mutex_ held)
  void publish_pending_mission();         // the mirror publishes what is staged (mutex_ not held)
  void publish_state();                   // the views, swarm/state, and the tick into the recorders' batch
  void flush_state_batch();               // swarm/state_batch: the ticks collected so far (none: nothing)
  void publish_events(const std::vector<WorldEvent>& events);
  // Lockstep: EVENT_AGENT_LOST (no answer within answer_timeout_s) or
  // EVENT_AGENT_JOINED (a lost agent answered the current tick again).
  void publish_agent_event(msg::WorldEventKind kind, VehicleId id, std::uint64_t tick);
  void run_realtime(const std::atomic<bool>& stop, std::uint64_t end_tick);
  // Lockstep. The tick thread publishes tick 0, then watches: it resends a
  // state no one answered (retransmit_s), declares agents and recorders lost
  // (answer_timeout_s) and advances itself then, or when nothing is awaited.
  // Otherwise the DDS receive thread that took the tick's last answer
  // advances (lockstep_advance_locked) and publishes the next state at once:
  // no hand-off to the tick thread and back per tick (docs/performance.md).
  void run_lockstep(const std::atomic<bool>& stop, std::uint64_t end_tick);
  // This tick's answers applied, physics one tick on, the next state
  // published; then counts what the new tick awaits (mutex_ held).
  void lockstep_advance_locked();
  // A listener saw the tick's last awaited answer (mutex_ held): advance here
  // if the tick thread lets listeners step; false: wake the tick thread.
  bool advance_from_listener_locked();
  void apply_lockstep_commands();         // this tick's answers, through faults_ if any
  void apply_realtime_commands();
  void log_progress();
  void report_end(double wall_seconds);   // the end line and the --stats file

  using Barrier = LockstepBarrier<dds::fdds::InstanceHandle_t>;  // recorders by their ack writer

  const Scenario scenario_;
  const SimOptions options_;
  std::unique_ptr<dds::Participant> participant_;
  MissionKeeper keeper_;
  WorldState world_;
  std::uint32_t epoch_ = 0;

  std::unique_ptr<dds::Writer<msg::SwarmState, msg::SwarmStatePubSubType>> state_writer_;
  std::unique_ptr<dds::Writer<msg::SwarmStateBatch, msg::SwarmStateBatchPubSubType>> batch_writer_;
  std::unique_ptr<dds::Writer<msg::WorldEvent, msg::WorldEventPubSubType>> event_writer_;
  std::unique_ptr<dds::Writer<msg::WorldInfo, msg::WorldInfoPubSubType>> info_writer_;
  std::unique_ptr<ViewPublisher> views_;
  // One per vehicle, on its command topic (ascending id).
  std::vector<std::unique_ptr<dds::Reader<msg::ControlCommand, msg::ControlCommandPubSubType>>> command_readers_;
  std::unique_ptr<dds::Reader<msg::CommandBatch, msg::CommandBatchPubSubType>> command_batch_reader_;  // all vehicles
  std::unique_ptr<dds::Reader<msg::RecorderAck, msg::RecorderAckPubSubType>> recorder_ack_reader_;
  std::unique_ptr<dds::MissionListener> mission_listener_;
  std::unique_ptr<MissionMirror> mission_mirror_;  // stages under mutex_, publishes without it
  msg::SwarmState state_msg_;
  std::vector<VehicleSnapshot> snapshots_;      // this tick's measured states (the views' input), reused
  msg::SwarmStateBatch batch_msg_;               // this batch's ticks so far (recorders, kTopicStateBatch)
  std::unique_ptr<SimulatedTimeFaults> faults_;  // lockstep with simulated-time command faults

  mutable std::mutex mutex_;
  std::condition_variable commands_cv_;
  CommandInbox inbox_;
  Barrier barrier_;
  RealtimePacer pacer_;
  SimRunStats stats_;                            // counted while running (mutex_), completed at the end
  CommandSenders<dds::fdds::InstanceHandle_t> senders_;  // the matched command writers
  std::map<dds::fdds::InstanceHandle_t, VehicleId> command_topic_of_;  // single command writers: their topic's vehicle (mutex_)
  // senders_'s partition look-up.
  const std::function<std::optional<std::vector<VehicleId>>(const dds::fdds::InstanceHandle_t&)> partitions_ =
      [this](const dds::fdds::InstanceHandle_t& writer) { return partition_vehicles(writer); };
  bool listeners_step_ = false;           // lockstep: run_lockstep is watching (mutex_)
  const std::atomic<bool>* stop_ = nullptr;  // lockstep: run()'s stop flag, for the listeners' steps
  std::uint64_t end_tick_ = 0;            // lockstep: the last tick published (mutex_)
  double next_progress_ = 0.0;
  ProgressMeter progress_{options_.duration_s};  // the progress line's total, speed and wall time left
  std::atomic<std::uint64_t> current_tick_{0};  // world_.tick, for the listener threads
  std::atomic<int> agent_processes_{0};         // senders_.alive(), for state_readers()
};

}  // namespace swarm
