#pragma once
// Topic-name helpers over the constants of idl/swarm.idl, and the embedded
// QoS profile XML (idl/qos_profiles.xml).
#include <cstdint>
#include <string>

#include "swarm_msgs/swarm.h"

namespace swarm::msg {

// The contents of idl/qos_profiles.xml, embedded at build time.
extern const char* const kQosProfilesXml;

// "swarm/vehicle_<id>/command": one command topic per vehicle (see swarm.idl).
std::string command_topic_name(std::uint32_t vehicle_id);

}  // namespace swarm::msg
