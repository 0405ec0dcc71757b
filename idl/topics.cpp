#include "swarm_msgs/topics.hpp"

namespace swarm::msg {

std::string vehicle_view_topic(std::uint32_t vehicle_id) {
  return kTopicVehiclePrefix + std::to_string(vehicle_id) + kTopicViewSuffix;
}

std::string vehicle_command_topic(std::uint32_t vehicle_id) {
  return kTopicVehiclePrefix + std::to_string(vehicle_id) + kTopicCommandSuffix;
}

std::string command_partition(std::uint32_t vehicle_id) { return kCommandPartitionPrefix + std::to_string(vehicle_id); }

std::uint32_t vehicle_of_command_partition(const std::string& partition) {
  const std::string prefix = kCommandPartitionPrefix;
  if (partition.size() <= prefix.size() || partition.size() > prefix.size() + 9 || partition.compare(0, prefix.size(), prefix) != 0)
    return 0;
  std::uint32_t id = 0;
  for (std::size_t i = prefix.size(); i < partition.size(); ++i) {
    if (partition[i] < '0' || partition[i] > '9') return 0;
    id = id * 10 + static_cast<std::uint32_t>(partition[i] - '0');
  }
  return id;
}

}  // namespace swarm::msg
