#pragma once
// What one agent computes per cycle, from what it has received, under the
// paper's law. The agent process, the in-process runner and the campaign call
// it through the law seam (core/control_law.hpp: PaperLaw), which also holds
// the other laws.
#include <optional>
#include <vector>

#include "core/formation_controller.hpp"
#include "core/vehicle_mode.hpp"
#include "core/vehicle_snapshot.hpp"

namespace swarm {

struct AgentCycleResult {
  QuadInput command;
  ForceBreakdown forces;
  std::uint32_t neighbours_lost = 0;  // constrained neighbours in failsafe, only avoided
  bool self_found = false;            // false: no state for this vehicle; command is zero
};

// The paper's law. `vehicles` holds every vehicle of the latest swarm state,
// `self` among them. config.law is not read: this is the paper's law whatever it names.
AgentCycleResult agent_cycle(VehicleId self, const std::vector<VehicleSnapshot>& vehicles,
                             const LocalFormation& formation, const std::optional<Vec2>& goal,
                             const std::vector<Obstacle>& obstacles, const ControllerConfig& config);

}  // namespace swarm
