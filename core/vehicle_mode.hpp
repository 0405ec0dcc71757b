#pragma once
// What the simulator says a vehicle is doing, as the agents see it in every
// swarm state (idl: VehicleState.mode). Its own header so that the agents'
// law (agent_cycle) does not depend on the simulated world.

namespace swarm {

enum class VehicleMode {
  kWaiting,   // no command received yet: on the ground / holding its start
  kActive,    // flying its agent's latest command (zero-order hold)
  kFailsafe,  // commands timed out: the simulator brakes it to a hover; only avoided by the others
};

inline const char* to_string(VehicleMode mode) {
  switch (mode) {
    case VehicleMode::kWaiting: return "waiting";
    case VehicleMode::kActive: return "active";
    case VehicleMode::kFailsafe: return "failsafe";
  }
  return "?";
}

}  // namespace swarm
