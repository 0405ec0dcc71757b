#pragma once
// The mission keeper's mirror on the mission topics (dds/mission_channel.hpp):
// late joiners get the newest revision from sim_world. A change is staged
// under the node's mutex and published once that mutex is released: in
// lockstep the keeper runs under it on a DDS listener thread, and Fast DDS
// delivers the sample to our own mission readers under its participant's
// lock, which its matching callbacks hold while they take the node's mutex
// (a lock-order inversion if published under it).
#include <atomic>
#include <memory>
#include <mutex>
#include <optional>

#include "core/mission.hpp"
#include "dds/mission_channel.hpp"
#include "dds/participant.hpp"

namespace swarm {

class MissionMirror {
 public:
  // Publishes `first` (the scenario's mission) at once.
  MissionMirror(dds::Participant& participant, const Mission& first);
  // With `guard` held: `mission` is to be mirrored (replaces one staged before).
  void stage(const Mission& mission);
  // With `guard` not held: publishes what is staged, in revision order
  // (staged missions are taken and published as one). Cheap when nothing is.
  void publish_staged(std::mutex& guard);

 private:
  std::unique_ptr<dds::MissionPublisher> publisher_;
  std::optional<Mission> staged_;     // guarded by the caller's `guard`
  std::atomic<bool> has_staged_{false};
  std::mutex publish_mutex_;          // taken before `guard`, never inside it
};

}  // namespace swarm
