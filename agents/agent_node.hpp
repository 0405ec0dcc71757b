#pragma once
// The agent process's node: one or more agents (one per vehicle id) sharing a
// participant. Each agent reads its own vehicle's view topic
// (swarm/vehicle_<id>/view: its own state and the neighbours its law needs)
// and keeps its own state (local formation, sequence numbers, loop
// statistics); one vehicle per process commands on its command topic, several
// answer each tick with one CommandBatch. One scheduler thread runs every
// agent's cycle at its deadline (realtime) or once per tick (lockstep). The law
// is a core/control_law.hpp ControlLaw: the scenario's controller.law unless
// the caller gives its own.
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "core/agent_cycle.hpp"
#include "core/agent_views.hpp"
#include "core/control_law.hpp"
#include "core/link_faults.hpp"
#include "core/neighbour_faults.hpp"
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
  double duration_s = 0.0;        // sim s seen in the views; 0: until stopped
  int status_every = 1;           // publish AgentStatus every n-th cycle
  double mission_wait_s = 5.0;    // lockstep: wall s to wait for the tick's mission revisions
  // Realtime: true runs each cycle as its state arrives (at most rate_hz, the
  // deadline loop as watchdog); false runs on the absolute-deadline timer alone.
  bool sync_to_state = true;
  // Realtime: per-link network faults j -> i on the neighbour entries of each
  // view, applied on receipt (core/neighbour_faults.hpp); own state untouched.
  // Lockstep views already carry sim_world's simulated-time faults: ignored there.
  LinkFaultSpec network_faults;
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
    std::unique_ptr<dds::Reader<msg::VehicleView, msg::VehicleViewPubSubType>> view_reader;
    msg::VehicleView latest_view;    // state_mutex_
    bool has_view = false;           // state_mutex_
    msg::VehicleView cycle_view;     // the view a cycle acts on (cycle_mutex_)
    bool cycle_view_valid = false;   // realtime: a view was there to take (cycle_mutex_)
    VehicleView view;                // cycle_view converted (cycle_mutex_), reused
    std::vector<VehicleSnapshot> vehicles;  // the law's input from it, reused
    std::unique_ptr<NeighbourFaults> network_faults;  // realtime --network-faults (cycle_mutex_)
    bool faults_received_any = false;                 // a view went through network_faults (cycle_mutex_)
    std::uint64_t faults_received_tick = 0;           // the newest such view's tick (cycle_mutex_)
    // One vehicle per process: its own writer on its command topic. Several:
    // none (the process's batch writer).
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

  void on_view(std::size_t agent, const msg::VehicleView& view);
  // state_mutex_ held: every hosted vehicle's latest view is of one tick of one
  // simulator (the tick's frame is here); `tick` is that tick.
  bool frame_complete_locked(std::uint64_t& tick) const;
  void refresh_mission();
  // Realtime --network-faults on a.view's neighbour entries (own state untouched).
  void apply_network_faults(Agent& a);
  // One agent's cycle on a.cycle_view.
  void cycle(Agent& agent, std::int64_t now_ns);
  void publish_hold_status(Agent& agent, const msg::VehicleView& last_view, std::int64_t now_ns);
  // Sends this cycle's commands (one CommandBatch, or one ControlCommand per
  // vehicle), then its statuses: the simulator's tick waits for the commands only.
  void send_pending();
  void run_lockstep_step(const std::atomic<bool>& stop);
  // The frame's views into the agents' cycle_view (cycle_mutex_ held); false: no complete frame.
  bool take_frame();
  // On the agents' cycle_view (one tick's frame); false: needs the mission, may not wait.
  bool lockstep_cycle(bool may_wait);
  void run_realtime_cycle(std::int64_t now_ns);
  // cycle_mutex_ held: each agent on its latest view, if fresh.
  void realtime_cycle(std::int64_t now_ns);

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
  std::unique_ptr<dds::MissionListener> mission_listener_;

  Mission mission_;  // the cycles' copy (cycle_mutex_), with the revisions it holds

  std::mutex cycle_mutex_;  // one cycle at a time (DDS thread or loop thread); guards what follows up to state_mutex_
  std::atomic<std::int64_t> last_cycle_steady_ns_{0};
  std::mutex state_mutex_;  // the agents' latest_view / has_view and what follows
  std::condition_variable state_cv_;
  bool has_state_ = false;        // a view has arrived
  bool lockstep_ = false;         // the newest view's lockstep flag
  std::uint64_t state_serial_ = 0;   // +1 per received view (retransmits included)

  std::uint64_t handled_serial_ = 0;
  std::uint64_t handled_tick_ = 0;
  bool handled_any_ = false;
  std::uint32_t epoch_ = 0;
  std::atomic<double> sim_time_{0.0};
};

}  // namespace swarm
