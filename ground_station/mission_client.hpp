#pragma once
// Changes the mission of a running swarm from any shell: reads the world
// (swarm/world_info) and the current mission, validates the change exactly as
// the scenario loader would, and publishes the next revision.
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "core/mission.hpp"
#include "dds/mission_channel.hpp"
#include "dds/participant.hpp"
#include "ground_station/injection.hpp"  // parse_injection: the commands' words -> the change to inject
#include "swarm_msgs/swarmPubSubTypes.h"

namespace swarm {

class MissionClient {
 public:
  // read_only_if_refused: when the participant's permissions grant no mission
  // writer (DDS Security, the observer's credentials), keep reading and refuse
  // every inject() with read_only_reason() instead of throwing DdsError.
  explicit MissionClient(const dds::ParticipantOptions& options, bool read_only_if_refused = false);
  ~MissionClient();
  dds::Participant& participant() { return *participant_; }
  // Empty when this client may change the mission; else why it may not.
  const std::string& read_only_reason() const { return read_only_reason_; }
  // Waits up to `wait_s` for the world and a complete mission; false if either is missing.
  bool connect(double wait_s);
  const WorldView& world() const { return world_; }
  // The world under the lock, for a caller that polls while DDS updates it;
  // nullopt until swarm/world_info arrived.
  std::optional<WorldView> known_world() const;
  Mission mission() const;
  // Validates and publishes. Returns the problems (nothing published) or empty.
  std::vector<std::string> inject(const TimelineEvent& event, double ack_timeout_s = kAckTimeout_s);
  // The CLI's and the console's wait for every reader's acknowledgement of a change.
  static constexpr double kAckTimeout_s = 3.0;

 private:
  std::unique_ptr<dds::Participant> participant_;
  std::string read_only_reason_;
  std::unique_ptr<dds::MissionListener> listener_;
  std::unique_ptr<dds::MissionPublisher> publisher_;
  std::unique_ptr<dds::Reader<msg::WorldInfo, msg::WorldInfoPubSubType>> info_reader_;
  // Where the vehicles are now (swarm/state), so an obstacle is never put on one.
  std::unique_ptr<dds::Reader<msg::SwarmState, msg::SwarmStatePubSubType>> state_reader_;
  std::vector<std::pair<VehicleId, Vec2>> positions_;
  mutable std::mutex mutex_;
  WorldView world_;
  bool have_world_ = false;
};

}  // namespace swarm
