#pragma once
// The fastddsgen type supports of idl/swarm.idl, named in swarm::msg (see swarm_msgs/swarm.h).
#include "fastddsgen/swarmPubSubTypes.h"
#include "swarm_msgs/swarm.h"
