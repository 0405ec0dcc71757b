#pragma once
// ground_station's node. Recording: subscribes to swarm/state, agent status,
// world events and the mission, computes the formation error metrics while the
// swarm flies and writes the run directory (recorder.hpp). Injection: reads
// the current mission, validates a change and publishes the next revision.
#include <atomic>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "core/formation_metrics.hpp"
#include "core/mission.hpp"
#include "core/scenario.hpp"
#include "dds/mission_channel.hpp"
#include "dds/participant.hpp"
#include "ground_station/recorder.hpp"
#include "swarm_msgs/swarmPubSubTypes.h"

namespace swarm {

struct RecordOptions {
  std::string run_dir;            // exact directory; empty: <out_base>/<scenario>-<date>-<time>
  std::string out_base = "runs";
  double duration_s = 0.0;        // sim s; 0: until stopped (or settled)
  bool until_settled = false;     // end once settled (scenario run.settle_tolerance_m / settle_hold_s)
  double live_interval_s = 5.0;   // sim s between live lines
  double idle_timeout_s = 0.0;    // wall s without states (since the start or the last state): end (0: never)
  std::string publish_mission = "auto";  // auto: only if none is seen; always; never
  bool quiet = false;
};

class GroundStationNode {
 public:
  GroundStationNode(const Scenario& scenario, const dds::ParticipantOptions& dds_options);
  ~GroundStationNode();

  // Record until the end condition or `stop`. Exit code: 0 ok (settled when
  // --until-settled), 3 duration reached without settling, 5 a lockstep record
  // with missing ticks after the first one received (process::ExitCode::kIncompleteRecord), 1 error.
  int record(const RecordOptions& options, const std::atomic<bool>& stop);

 private:
  struct Recording;  // one record() call's state (ground_station_node.cpp)

  // The steps of record(), in the order of one pass of its loop.
  void adopt_or_publish_mission(const RecordOptions& options, const std::atomic<bool>& stop);
  bool drain(Recording& run);  // false: nothing arrived
  void handle_mission(Recording& run);
  void handle_events(Recording& run);
  void handle_statuses(Recording& run);
  void handle_states(Recording& run);      // sets run.done at the end condition
  void check_idle_timeout(Recording& run);  // sets run.done after idle_timeout_s without states
  void note_pace(Recording& run, const msg::SwarmState& s);  // real-time factor, late ticks, slow warnings

  void on_batch(const msg::SwarmStateBatch& batch);
  void on_status(const msg::AgentStatus& s);
  void on_event(const msg::WorldEvent& e);

  const Scenario scenario_;
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::MissionListener> mission_listener_;
  std::unique_ptr<dds::MissionPublisher> mission_publisher_;
  std::unique_ptr<dds::Reader<msg::SwarmStateBatch, msg::SwarmStateBatchPubSubType>> batch_reader_;  // record: every tick
  std::unique_ptr<dds::Reader<msg::AgentStatus, msg::AgentStatusPubSubType>> status_reader_;
  std::unique_ptr<dds::Reader<msg::WorldEvent, msg::WorldEventPubSubType>> event_reader_;
  std::unique_ptr<dds::Writer<msg::RecorderAck, msg::RecorderAckPubSubType>> ack_writer_;

  std::mutex mutex_;
  std::deque<msg::SwarmState> states_;
  std::deque<msg::AgentStatus> statuses_;
  std::deque<msg::WorldEvent> events_;
  bool ack_withheld_ = false;         // lockstep: backlog too long, drain() acknowledges
  msg::RecorderAck latest_ack_;       // the newest lockstep tick received
};

}  // namespace swarm
