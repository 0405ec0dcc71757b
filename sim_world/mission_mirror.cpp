#include "sim_world/mission_mirror.hpp"

namespace swarm {

MissionMirror::MissionMirror(dds::Participant& participant, const Mission& first)
    : publisher_(std::make_unique<dds::MissionPublisher>(participant)) {
  publisher_->publish(first);
}

void MissionMirror::stage(const Mission& mission) {
  staged_ = mission;
  has_staged_.store(true);
}

void MissionMirror::publish_staged(std::mutex& guard) {
  if (!has_staged_.load()) return;  // the common case, once per command: no lock
  std::lock_guard<std::mutex> publishing(publish_mutex_);  // in revision order: take and publish as one
  std::optional<Mission> m;
  {
    std::lock_guard<std::mutex> lock(guard);
    m.swap(staged_);
    has_staged_.store(false);
  }
  if (m) publisher_->publish(*m);
}

}  // namespace swarm
