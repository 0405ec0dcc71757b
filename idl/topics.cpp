#include "swarm_msgs/topics.hpp"

namespace swarm::msg {

std::string command_topic_name(std::uint32_t vehicle_id) {
  return kTopicCommandPrefix + std::to_string(vehicle_id) + kTopicCommandSuffix;
}

}  // namespace swarm::msg
