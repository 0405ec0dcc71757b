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
  double idle_timeout_s = 0.0;    // wall s without states after the first one: end (0: never)
  std::string publish_mission = "auto";  // auto: only if none is seen; always; never
  bool quiet = false;
};

class GroundStationNode {
 public:
  GroundStationNode(const Scenario& scenario, const dds::ParticipantOptions& dds_options);
  ~GroundStationNode();

  // Record until the end condition or `stop`. Exit code: 0 ok (settled when
  // --until-settled), 3 duration reached without settling, 1 error.
  int record(const RecordOptions& options, const std::atomic<bool>& stop);

 private:
  void on_state(const msg::SwarmState& s);
  void on_status(const msg::AgentStatus& s);
  void on_event(const msg::WorldEvent& e);

  const Scenario scenario_;
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::MissionListener> mission_listener_;
  std::unique_ptr<dds::MissionPublisher> mission_publisher_;
  std::unique_ptr<dds::Reader<msg::SwarmState, msg::SwarmStatePubSubType>> state_reader_;
  std::unique_ptr<dds::Reader<msg::AgentStatus, msg::AgentStatusPubSubType>> status_reader_;
  std::unique_ptr<dds::Reader<msg::WorldEvent, msg::WorldEventPubSubType>> event_reader_;

  std::mutex mutex_;
  std::deque<msg::SwarmState> states_;
  std::deque<msg::AgentStatus> statuses_;
  std::deque<msg::WorldEvent> events_;
  bool recording_ = false;
};

}  // namespace swarm
