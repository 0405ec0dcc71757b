#pragma once
// The message types of idl/swarm.idl as the code uses them. fastddsgen puts
// them in the versioned module's namespace, swarm::msg::v2 (the contract
// version is part of every DDS type name, idl/swarm.idl); this header brings
// them into swarm::msg, so the code names swarm::msg::SwarmState and a
// version bump changes this one line, not every user.
#include "fastddsgen/swarm.h"

namespace swarm::msg {
using namespace swarm::msg::v2;
static_assert(kContractVersion == 2, "idl/swarm.idl bumped its contract version: update the module named here");
}  // namespace swarm::msg
