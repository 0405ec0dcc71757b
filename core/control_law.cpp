#include "core/control_law.hpp"

#include <algorithm>
#include <iterator>

namespace swarm {

const VehicleSnapshot* find_snapshot(VehicleId self, const std::vector<VehicleSnapshot>& vehicles) {
  for (const auto& v : vehicles)
    if (v.id == self) return &v;
  return nullptr;
}

void apply_safety_layer(const VehicleSnapshot& me, const std::vector<const VehicleSnapshot*>& neighbours,
                        const std::vector<Obstacle>& obstacles, const ControllerConfig& config, ForceBreakdown& forces) {
  std::vector<SafetyNeighbour> safety_neighbours;
  safety_neighbours.reserve(neighbours.size());
  // Only an active vehicle runs the safety filter this cycle and takes its share.
  for (const VehicleSnapshot* v : neighbours)
    safety_neighbours.push_back({v->state.position.head<2>(), v->state.velocity.head<2>(), v->mode == VehicleMode::kActive});
  const SafetyResult safe = safety_filter(me.state.position.head<2>(), me.state.velocity.head<2>(), forces.total,
                                          safety_neighbours, obstacles, config.position, config.safety);
  forces.safety = safe.force - forces.total;
  forces.safety_active = safe.active;
  forces.total = safe.force;
}

void apply_safety_layer(VehicleId self, const VehicleSnapshot& me, const std::vector<VehicleSnapshot>& vehicles,
                        const std::vector<Obstacle>& obstacles, const ControllerConfig& config, ForceBreakdown& forces) {
  std::vector<const VehicleSnapshot*> neighbours;
  neighbours.reserve(vehicles.size());
  for (const auto& v : vehicles)
    if (v.id != self) neighbours.push_back(&v);
  apply_safety_layer(me, neighbours, obstacles, config, forces);
}

namespace {

void merge_sorted(const std::vector<std::size_t>& a, const std::vector<std::size_t>& b, std::vector<std::size_t>& out) {
  out.clear();
  out.reserve(a.size() + b.size());
  std::set_union(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(out));
}

void paper_law_needed(VehicleId self, const SwarmNeighbourhood& swarm, const LocalFormation& formation,
                      std::vector<std::size_t>& indices_out) {
  PaperLawReach reach;
  paper_law_reach(self, swarm, formation, reach);
  merge_sorted(reach.potential, reach.safety, indices_out);
}

}  // namespace

void ControlLaw::needed_vehicles(VehicleId self, const SwarmNeighbourhood& swarm, const LocalFormation& formation,
                                 std::vector<std::size_t>& indices_out) const {
  paper_law_needed(self, swarm, formation, indices_out);
}

void PaperLaw::needed_vehicles(VehicleId self, const SwarmNeighbourhood& swarm, const LocalFormation& formation,
                               std::vector<std::size_t>& indices_out) const {
  paper_law_needed(self, swarm, formation, indices_out);
}

void FlockingLaw::needed_vehicles(VehicleId self, const SwarmNeighbourhood& swarm, const LocalFormation&,
                                  std::vector<std::size_t>& indices_out) const {
  indices_out.clear();
  std::vector<std::size_t> mine;
  swarm.indices_of(self, mine);
  if (mine.empty()) return;
  std::vector<std::size_t> lattice, safety;
  // flocking_acceleration skips a neighbour at or beyond r; the pair errors use the same cut.
  vehicles_within_reach(swarm.vehicles()[mine.back()], swarm, config_.flocking.range_ratio * config_.flocking.lattice_distance,
                        lattice, safety);
  merge_sorted(lattice, safety, indices_out);
}

AgentCycleResult PaperLaw::compute(const AgentView& view) const {
  if (view.neighbourhood)
    return agent_cycle(view.self, *view.neighbourhood, view.formation, view.goal, view.obstacles, config_);
  return agent_cycle(view.self, view.vehicles, view.formation, view.goal, view.obstacles, config_);
}

AgentCycleResult FlockingLaw::compute(const AgentView& view) const {
  AgentCycleResult out;
  const VehicleSnapshot* me = find_snapshot(view.self, view.vehicles);
  if (!me) return out;
  out.self_found = true;
  std::vector<FlockingNeighbour> neighbours;
  neighbours.reserve(view.vehicles.size());
  for (const auto& v : view.vehicles) {
    if (v.id == view.self) continue;
    const bool cooperative = v.mode != VehicleMode::kFailsafe;
    if (!cooperative) ++out.neighbours_lost;
    neighbours.push_back({v.state.position.head<2>(), v.state.velocity.head<2>(), cooperative});
  }
  const Vec2 q = me->state.position.head<2>();
  const FlockingAcceleration u =
      flocking_acceleration(q, me->state.velocity.head<2>(), neighbours, view.goal, view.obstacles, config_.flocking);
  const double scale = config_.flocking.displacement_per_acceleration;
  out.forces.formation = scale * (u.gradient + u.consensus);
  out.forces.goal = scale * u.navigation;
  out.forces.obstacle = scale * u.obstacle;
  out.forces.total = scale * u.total;
  // The status's pair errors: d - |q_j - q_i| over the cooperative lattice neighbours (within r).
  const double d = config_.flocking.lattice_distance;
  for (const auto& v : view.vehicles) {
    if (v.id == view.self || v.mode == VehicleMode::kFailsafe) continue;
    const double distance = (v.state.position.head<2>() - q).norm();
    if (distance < config_.flocking.range_ratio * d) out.forces.errors.push_back({v.id, d - distance});
  }
  apply_safety_layer(view.self, *me, view.vehicles, view.obstacles, config_, out.forces);
  out.command = position_control(me->state, out.forces.total, config_);
  return out;
}

std::unique_ptr<const ControlLaw> make_law(const ControllerConfig& config) {
  switch (config.law) {
    case ControlLawKind::kFlocking: return std::make_unique<FlockingLaw>(config);
    case ControlLawKind::kPaper: break;
  }
  return std::make_unique<PaperLaw>(config);
}

}  // namespace swarm
