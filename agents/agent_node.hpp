#pragma once
// The agent process's node: one or more agents (one per vehicle id) sharing a
// participant. Each agent keeps its own state (formation view, sequence
// numbers, loop statistics) and its own command topic; one scheduler thread
// runs every agent's cycle at its deadline (realtime) or once per tick
// (lockstep). The law is a core/control_law.hpp ControlLaw: the scenario's
// controller.law unless the caller gives its own.
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "core/agent_cycle.hpp"
#include "core/control_law.hpp"
#include "core/link_faults.hpp"
#include "core/scenario.hpp"
#include "dds/mission_channel.hpp"
#include "dds/participant.hpp"
#include "swarm_msgs/swarmPubSubTypes.h"

namespace swarm {

// "3", "1-25", "1,2,5-7" -> ids. Throws std::invalid_argument naming the bad part.
std::vector<VehicleId> parse_id_list(const std::string& text);

struct AgentOptions {
  std::vector<VehicleId> ids;
  double rate_hz = 0.0;           // 0: the scenario's agent.rate_hz
  double input_timeout_s = 0.0;   // 0: the scenario's agent.input_timeout_s
  double duration_s = 0.0;        // sim s seen in swarm/state; 0: until stopped
  int status_every = 1;           // publish AgentStatus every n-th cycle
  double mission_wait_s = 5.0;    // lockstep: wall s to wait for the tick's mission revisions
  // Realtime: true runs each cycle as its state arrives (at most rate_hz, the
  // deadline loop as watchdog); false runs on the absolute-deadline timer alone.
  bool sync_to_state = true;
};

class AgentNode {
 public:
  // `law` null: make_law(scenario.controller).
  AgentNode(const Scenario& scenario, const AgentOptions& options, const dds::ParticipantOptions& dds_options,
            std::shared_ptr<const ControlLaw> law = nullptr);
  ~AgentNode();
  int run(const std::atomic<bool>& stop);

 private:
  struct Agent {
    VehicleId id = 0;
    LocalFormation formation;
    // One vehicle per process: its own writer on kTopicCommand, in its
    // vehicle's partition. Several: none (the process's batch writer).
    std::unique_ptr<dds::Writer<msg::ControlCommand, msg::ControlCommandPubSubType>> writer;
    msg::ControlCommand last_command;
    bool has_command = false;
    bool command_pending = false;    // answered this cycle, not sent yet (send_pending)
    msg::AgentStatus pending_status;  // reused: no allocation per cycle once flying
    bool status_pending = false;
    std::uint64_t sequence = 0;
    std::uint64_t cycles = 0;
    std::uint64_t overruns = 0;  // written by the loop thread too: cycle_mutex_
    std::int64_t last_cycle_ns = 0;
    bool holding = false;  // inputs stale: not commanding, the simulator's failsafe flies
  };

  void on_state(const msg::SwarmState& state);
  void refresh_mission();
  void cycle(Agent& agent, const msg::SwarmState& state, const std::vector<VehicleSnapshot>& vehicles,
             std::int64_t now_ns);
  void publish_hold_status(Agent& agent, const msg::SwarmState& last_state, std::int64_t now_ns);
  // Lockstep with simulated-time state faults: each agent acts on its view.
  void answer_views(const msg::SwarmState& state, std::int64_t now_ns);
  void answer_not_commanding(Agent& agent, const msg::SwarmState& state, std::int64_t now_ns);
  // Sends this cycle's commands (one CommandBatch, or one ControlCommand per
  // vehicle), then its statuses: the simulator's tick waits for the commands only.
  void send_pending();
  void run_lockstep_step(const std::atomic<bool>& stop);
  bool lockstep_cycle(const msg::SwarmState& state, bool may_wait);  // false: needs the mission, may not wait
  void run_realtime_cycle(std::int64_t now_ns);
  void realtime_cycle(const msg::SwarmState* state, std::int64_t now_ns);  // cycle_mutex_ held

  const Scenario scenario_;
  const AgentOptions options_;
  const double rate_hz_;
  const double input_timeout_s_;
  const std::shared_ptr<const ControlLaw> law_;
  std::unique_ptr<dds::Participant> participant_;
  std::vector<Agent> agents_;
  std::unique_ptr<dds::Writer<msg::AgentStatus, msg::AgentStatusPubSubType>> status_writer_;
  // Several vehicles: their commands as one sample per cycle (idl/swarm.idl, kTopicCommandBatch).
  std::unique_ptr<dds::Writer<msg::CommandBatch, msg::CommandBatchPubSubType>> batch_writer_;
  msg::CommandBatch batch_;  // reused (cycle_mutex_)
  std::unique_ptr<dds::Reader<msg::SwarmState, msg::SwarmStatePubSubType>> state_reader_;
  std::unique_ptr<dds::MissionListener> mission_listener_;

  Mission mission_;  // the cycles' copy (cycle_mutex_), with the revisions it holds

  std::mutex cycle_mutex_;  // one cycle at a time (DDS thread or loop thread); guards what follows up to state_mutex_
  std::vector<VehicleSnapshot> snapshot_;  // reused per cycle
  StateHistory<std::vector<VehicleSnapshot>> history_;  // lockstep views: the samples they refer to
  std::atomic<std::int64_t> last_cycle_steady_ns_{0};
  std::mutex state_mutex_;
  std::condition_variable state_cv_;
  msg::SwarmState latest_state_;  // state_mutex_
  bool has_state_ = false;        // state_mutex_
  std::uint64_t state_serial_ = 0;   // +1 per received sample (retransmits included)

  std::uint64_t handled_serial_ = 0;
  std::uint64_t handled_tick_ = 0;
  bool handled_any_ = false;
  std::uint32_t epoch_ = 0;
  std::atomic<double> sim_time_{0.0};
};

}  // namespace swarm
