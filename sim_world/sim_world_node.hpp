#pragma once
// sim_world's node: adapts DDS to the pure World (core/world.hpp). It owns the
// participant, publishes swarm/state every tick, takes every vehicle's command
// from swarm/command (a partition per vehicle), keeps the mission (it is the mission's keeper: it mirrors
// the newest revision it sees and applies the scenario timeline) and publishes
// world events.
#include <atomic>
#include <chrono>
#include <limits>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "core/link_faults.hpp"
#include "core/mission.hpp"
#include "core/scenario.hpp"
#include "core/world.hpp"
#include "dds/mission_channel.hpp"
#include "dds/participant.hpp"
#include "process/progress.hpp"
#include "swarm_msgs/swarmPubSubTypes.h"

namespace swarm {

enum class ClockMode { kRealtime, kLockstep };

// A realtime run slower than this fraction of the requested factor over a 1 s
// window is warned about and counted (slow_windows).
constexpr double kSlowFactor = 0.95;

struct SimOptions {
  ClockMode clock = ClockMode::kRealtime;
  double duration_s = 0.0;            // sim s; 0: until stopped
  double start_timeout_s = 30.0;      // wall s to wait for every agent (and readers) before tick 0
  int min_state_readers = 0;          // also wait for this many matched state readers (state_readers())
  double answer_timeout_s = 10.0;     // lockstep, wall s: a live agent silent this long at a tick is lost
                                      // (a killed agent is noticed sooner, by liveliness: 1 s lease)
  double retransmit_s = 0.05;         // lockstep, wall s: resend the tick's state (best-effort loss)
  double realtime_factor = 1.0;       // realtime: sim seconds per wall second
  double progress_interval_s = 10.0;  // sim s between progress lines
  std::string stats_path;             // if set: JSON with rates and latency at the end
  // Lockstep only: latency and loss in simulated time (core/link_faults.hpp)
  // on the states each agent receives and on the commands it answers.
  LinkFaultSpec state_faults;
  LinkFaultSpec command_faults;
};

class SimWorldNode {
 public:
  using Clock = std::chrono::steady_clock;
  SimWorldNode(const Scenario& scenario, const SimOptions& options, const dds::ParticipantOptions& dds_options);
  ~SimWorldNode();
  // Runs until the duration elapses or `stop` is set. Returns a process exit code.
  int run(const std::atomic<bool>& stop);

 private:
  struct CommandSlot {
    msg::ControlCommand latest;
    bool has_command = false;
    std::uint64_t applied_sequence = 0;   // realtime: last sequence applied to the world
    bool applied_any = false;
    std::uint64_t received = 0;
    std::uint64_t rejected = 0;           // refused: a non-finite input
    bool lost = false;                    // lockstep: declared lost after answer_timeout_s
    std::uint64_t lost_tick = 0;          // lockstep: the tick it was declared lost at
    std::uint64_t counted_tick = 0;       // lockstep: tick + 1 whose answer was counted down (0: none)
    bool live_writer = false;             // an alive command writer in this vehicle's partition (as last refreshed)
  };
  // A matched command writer: the vehicle of its partition, once known.
  struct CommandWriter {
    bool batch = false;              // a CommandBatch writer (kTopicCommandBatch)
    bool resolved = false;           // its partitions are known (discovery data arrived)
    std::vector<VehicleId> vehicles;  // of its vehicle partitions; a ControlCommand writer has exactly one
    bool alive = true;
  };
  // A recording ground station (lockstep): the newest tick it acknowledged.
  struct RecorderSlot {
    bool acked_any = false;
    std::uint64_t tick = 0;
    bool lost = false;                    // declared lost after answer_timeout_s, until it is within the window again
    std::uint64_t joined_tick = 0;        // the tick it matched at: the window counts from here until its first ack
  };

  bool wait_for_start(const std::atomic<bool>& stop);
  // Matched readers of the states: agent processes and dashboards on
  // swarm/state, recorders on swarm/state_batch.
  int state_readers() const { return state_writer_->matched() + batch_writer_->matched(); }
  void on_command(const msg::ControlCommand& command, const dds::fdds::InstanceHandle_t& writer);
  void on_command_batch(const msg::CommandBatch& batch, const dds::fdds::InstanceHandle_t& writer);
  // One command from `writer` (of a batch or alone); true if it was the
  // tick's last awaited answer (wake the tick thread). mutex_ held.
  bool accept_command_locked(const msg::ControlCommand& command, const CommandWriter& writer, std::int64_t now_ns);
  void on_command_writer(const dds::fdds::InstanceHandle_t& writer, bool alive, bool batch);
  // `writer` with the vehicles of the partitions it publishes in (none
  // while its discovery data is not here, nor for a ControlCommand writer in
  // other than one vehicle partition); mutex_ held.
  const CommandWriter& command_writer_locked(const dds::fdds::InstanceHandle_t& writer, bool batch);
  void refresh_live_writers_locked();     // CommandSlot::live_writer from command_writers_ (mutex_ held)
  void on_recorder_ack(const msg::RecorderAck& ack, const dds::fdds::InstanceHandle_t& recorder);
  void on_recorder_writer(const dds::fdds::InstanceHandle_t& recorder, bool alive);
  // Every live agent answered this tick and no live recorder lags it by more
  // than msg::kRecorderWindowTicks; sets outstanding_ (mutex_ held).
  bool tick_answered_locked();
  static bool recorder_behind_locked(const RecorderSlot& slot, std::uint64_t tick);  // waited for at `tick`
  // A recorder first seen now (its match or its first ack, whichever comes
  // first): its window counts from the current tick.
  RecorderSlot joining_recorder() const { return RecorderSlot{false, 0, false, current_tick_.load()}; }
  void wait_for_recorders_at_end();       // every recorder acknowledged every batch (bounded wait)
  // A listener's answer to `answered_tick`: counts it down once per slot and
  // tick; true when it was the last outstanding one (wake the tick thread).
  bool count_answer_locked(std::uint64_t& counted_tick, std::uint64_t answered_tick);
  void sync_mission();                    // adopt newer DDS revisions, apply timeline; a change goes to pending_mission_
  void publish_pending_mission();         // mirrors pending_mission_ on the mission topics (mutex_ not held)
  void publish_state();                   // swarm/state, and the tick into the recorders' batch
  void flush_state_batch();               // swarm/state_batch: the ticks collected so far (none: nothing)
  void publish_events(const std::vector<WorldEvent>& events);
  // Lockstep: EVENT_AGENT_LOST (no answer within answer_timeout_s) or
  // EVENT_AGENT_JOINED (a lost agent answered the current tick again).
  void publish_agent_event(msg::WorldEventKind kind, VehicleId id, std::uint64_t tick);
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
  void pace_realtime(Clock::time_point& next_wall, Clock::duration wall_period);  // sleep to the next tick, or slip
  void update_real_time_factor();         // once per tick: the 1 s window factor, warned about when slow
  void write_stats(double wall_seconds) const;

  const Scenario scenario_;
  const SimOptions options_;
  std::unique_ptr<dds::Participant> participant_;
  WorldState world_;
  Mission mission_;
  std::size_t next_timeline_event_ = 0;
  RedealWatch redeal_;  // the keeper's re-deal of a stalled shape, as run_in_process does it
  std::uint32_t epoch_ = 0;

  std::unique_ptr<dds::Writer<msg::SwarmState, msg::SwarmStatePubSubType>> state_writer_;
  std::unique_ptr<dds::Writer<msg::SwarmStateBatch, msg::SwarmStateBatchPubSubType>> batch_writer_;
  std::unique_ptr<dds::Writer<msg::WorldEvent, msg::WorldEventPubSubType>> event_writer_;
  std::unique_ptr<dds::Writer<msg::WorldInfo, msg::WorldInfoPubSubType>> info_writer_;
  std::unique_ptr<dds::Reader<msg::ControlCommand, msg::ControlCommandPubSubType>> command_reader_;  // all vehicles
  std::unique_ptr<dds::Reader<msg::CommandBatch, msg::CommandBatchPubSubType>> command_batch_reader_;  // all vehicles
  std::unique_ptr<dds::Reader<msg::RecorderAck, msg::RecorderAckPubSubType>> recorder_ack_reader_;
  std::unique_ptr<dds::MissionListener> mission_listener_;
  std::unique_ptr<dds::MissionPublisher> mission_publisher_;
  std::optional<Mission> pending_mission_;  // changed, not yet mirrored (mutex_)
  std::atomic<bool> mission_pending_{false};  // pending_mission_ holds one
  std::mutex mission_publish_mutex_;        // publishes in revision order; taken before mutex_, never inside it
  msg::SwarmState state_msg_;
  msg::SwarmStateBatch batch_msg_;               // this batch's ticks so far (recorders, kTopicStateBatch)
  std::unique_ptr<SimulatedTimeFaults> faults_;  // lockstep with simulated-time faults
  std::map<VehicleId, double> view_phase_;       // this tick: when each agent's view arrived (0: nothing new)

  mutable std::mutex mutex_;
  std::condition_variable commands_cv_;
  std::map<VehicleId, CommandSlot> commands_;
  std::map<dds::fdds::InstanceHandle_t, RecorderSlot> recorders_;  // lockstep: the live ack writers
  std::map<dds::fdds::InstanceHandle_t, CommandWriter> command_writers_;
  std::uint64_t commands_foreign_ = 0;     // refused: vehicle_id is not its writer's partition
  std::uint64_t commands_unverified_ = 0;  // dropped: the writer's partition not discovered yet
  std::uint64_t command_samples_single_ = 0;  // ControlCommand samples taken (mutex_)
  std::uint64_t command_samples_batch_ = 0;   // CommandBatch samples taken (mutex_)
  std::vector<float> latencies_ms_;       // sense-to-actuate, wall ms
  int outstanding_ = 0;                   // lockstep: answers this tick still awaited (as last counted)
  bool listeners_step_ = false;           // lockstep: run_lockstep is watching (mutex_)
  const std::atomic<bool>* stop_ = nullptr;  // lockstep: run()'s stop flag, for the listeners' steps
  std::uint64_t end_tick_ = 0;            // lockstep: the last tick published (mutex_)
  std::uint64_t listener_steps_ = 0;      // lockstep: ticks advanced by a DDS receive thread (mutex_)
  std::uint64_t wakeups_avoided_ = 0;     // lockstep: answers that did not wake the tick thread
  std::uint64_t states_published_ = 0;
  std::uint64_t retransmissions_ = 0;
  std::uint64_t recorder_timeouts_ = 0;   // lockstep: recorders declared lost after answer_timeout_s
  std::uint64_t late_ticks_ = 0;          // realtime: ticks that started late by > 1 period (the schedule slipped)
  double slipped_s_ = 0.0;                // realtime: wall s the schedule slipped (simulated time fell behind)
  std::uint64_t behind_run_ = 0;          // realtime: consecutive ticks started > half a period behind schedule
  std::uint64_t longest_burst_ = 0;       // realtime: the longest such run (a catch-up burst)
  // Real-time factor over windows of >= 1 s of wall time.
  Clock::time_point window_start_wall_{};
  double window_start_sim_ = 0.0;
  double window_factor_ = 0.0;            // the latest window's (0: none yet)
  double min_window_factor_ = std::numeric_limits<double>::quiet_NaN();
  std::uint64_t slow_windows_ = 0;        // realtime: windows below kSlowFactor x the requested factor
  Clock::time_point last_slow_warning_{};
  std::uint64_t collisions_ = 0;
  double next_progress_ = 0.0;
  ProgressMeter progress_{options_.duration_s};  // the progress line's total, speed and wall time left
  std::atomic<std::uint64_t> current_tick_{0};  // world_.tick, for the listener threads
};

}  // namespace swarm
