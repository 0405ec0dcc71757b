#pragma once
// Topic-name helpers over the constants of idl/swarm.idl, and the embedded
// QoS profile XML (idl/qos_profiles.xml).
#include <cstdint>
#include <string>

#include "swarm_msgs/swarm.h"

namespace swarm::msg {

// The contents of idl/qos_profiles.xml, embedded at build time.
extern const char* const kQosProfilesXml;

// "swarm/vehicle_<id>/view": sim_world -> vehicle <id>'s agent, one VehicleView
// per tick (kQosVehicleWriter / kQosVehicleReader).
std::string vehicle_view_topic(std::uint32_t vehicle_id);
// "swarm/vehicle_<id>/command": vehicle <id>'s agent -> sim_world, one
// ControlCommand per cycle (kQosVehicleWriter / kQosStreamReader).
std::string vehicle_command_topic(std::uint32_t vehicle_id);

// "vehicle_<id>": the partition of vehicle <id>'s commands in a CommandBatch on
// kTopicCommandBatch (see swarm.idl).
std::string command_partition(std::uint32_t vehicle_id);
// The vehicle id of a partition "vehicle_<id>"; 0 if the name is not of that form.
std::uint32_t vehicle_of_command_partition(const std::string& partition);

}  // namespace swarm::msg
