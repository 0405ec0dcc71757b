#include "core/agent_cycle.hpp"

#include <algorithm>

#include "core/control_law.hpp"

namespace swarm {

AgentCycleResult agent_cycle(VehicleId self, const std::vector<VehicleSnapshot>& vehicles,
                             const LocalFormation& formation, const std::optional<Vec2>& goal,
                             const std::vector<Obstacle>& obstacles, const ControllerConfig& config) {
  AgentCycleResult out;
  const VehicleSnapshot* me = nullptr;
  std::vector<Neighbour> neighbours;
  neighbours.reserve(vehicles.size());
  for (const auto& v : vehicles) {
    if (v.id == self) { me = &v; continue; }
    // A vehicle in failsafe has lost its agent: avoid it, do not pull on it.
    const bool cooperative = v.mode != VehicleMode::kFailsafe;
    if (!cooperative && std::binary_search(formation.constrained.begin(), formation.constrained.end(),
                                           ConstrainedNeighbour{v.id, 0.0, 0.0},
                                           [](const auto& a, const auto& b) { return a.id < b.id; }))
      ++out.neighbours_lost;
    neighbours.push_back({v.id, v.state.position.head<2>(), cooperative});
  }
  if (!me) return out;
  out.self_found = true;
  const Vec2 position = me->state.position.head<2>();
  out.forces = total_force(position, neighbours, formation, goal, obstacles, config.obstacle);
  apply_safety_layer(self, *me, vehicles, obstacles, config, out.forces);
  out.command = position_control(me->state, out.forces.total, config);
  return out;
}

}  // namespace swarm
