#pragma once
// One vehicle as the agents see it in a swarm state: its id, state and mode.
// A header of its own so the DDS translators can name it without linking the
// agent's control law.
#include "core/formation.hpp"  // VehicleId
#include "core/quadrotor_dynamics.hpp"
#include "core/vehicle_mode.hpp"

namespace swarm {

struct VehicleSnapshot {
  VehicleId id = 0;
  QuadState state;
  VehicleMode mode = VehicleMode::kWaiting;
};

}  // namespace swarm
