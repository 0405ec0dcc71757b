#include "core/agent_cycle.hpp"

#include <algorithm>
#include <cmath>

namespace swarm {
namespace {

bool is_constrained(const LocalFormation& formation, VehicleId id) {
  return std::binary_search(formation.constrained.begin(), formation.constrained.end(), ConstrainedNeighbour{id, 0.0, 0.0},
                            [](const auto& a, const auto& b) { return a.id < b.id; });
}

// Eq. (26), the safety layer and the position loop for `me`, over `others`
// (every vehicle the law can be moved by, self excluded, in the state's order:
// the sums run in that order).
void fly(const VehicleSnapshot& me, const std::vector<const VehicleSnapshot*>& others, const LocalFormation& formation,
         const std::optional<Vec2>& goal, const std::vector<Obstacle>& obstacles, const ControllerConfig& config,
         AgentCycleResult& out) {
  std::vector<Neighbour> neighbours;
  std::vector<SafetyNeighbour> safety_neighbours;
  neighbours.reserve(others.size());
  safety_neighbours.reserve(others.size());
  for (const VehicleSnapshot* v : others) {
    // A vehicle in failsafe has lost its agent: avoid it, do not pull on it.
    neighbours.push_back({v->id, v->state.position.head<2>(), v->mode != VehicleMode::kFailsafe});
    // Only an active vehicle runs the safety filter this cycle and takes its share.
    safety_neighbours.push_back({v->state.position.head<2>(), v->state.velocity.head<2>(), v->mode == VehicleMode::kActive});
  }
  out.self_found = true;
  const Vec2 position = me.state.position.head<2>();
  out.forces = total_force(position, neighbours, formation, goal, obstacles, config.obstacle);
  const SafetyResult safe = safety_filter(position, me.state.velocity.head<2>(), out.forces.total, safety_neighbours,
                                          obstacles, config.position, config.safety);
  out.forces.safety = safe.force - out.forces.total;
  out.forces.safety_active = safe.active;
  out.forces.total = safe.force;
  out.command = position_control(me.state, out.forces.total, config);
}

double planar_speed(const VehicleSnapshot& v) { return v.state.velocity.head<2>().norm(); }

}  // namespace

SwarmNeighbourhood::SwarmNeighbourhood(const std::vector<VehicleSnapshot>& vehicles, const ControllerConfig& config)
    : vehicles_(vehicles),
      grid_(std::isfinite(config.safety.range) && config.safety.range > 0.0 ? config.safety.range : 1.0) {
  std::vector<Eigen::Vector2d> planar;
  planar.reserve(vehicles.size());
  by_id_.reserve(vehicles.size());
  for (std::size_t i = 0; i < vehicles.size(); ++i) {
    planar.emplace_back(vehicles[i].state.position.head<2>());
    by_id_.emplace_back(vehicles[i].id, i);
    const double speed = planar_speed(vehicles[i]);
    if (!(speed <= max_planar_speed_)) max_planar_speed_ = speed;  // NaN sticks
  }
  grid_.rebuild(planar);
  std::sort(by_id_.begin(), by_id_.end());
}

void SwarmNeighbourhood::indices_of(VehicleId id, std::vector<std::size_t>& out) const {
  for (auto it = std::lower_bound(by_id_.begin(), by_id_.end(), std::make_pair(id, std::size_t{0}));
       it != by_id_.end() && it->first == id; ++it)
    out.push_back(it->second);
}

AgentCycleResult agent_cycle(VehicleId self, const std::vector<VehicleSnapshot>& vehicles,
                             const LocalFormation& formation, const std::optional<Vec2>& goal,
                             const std::vector<Obstacle>& obstacles, const ControllerConfig& config) {
  AgentCycleResult out;
  const VehicleSnapshot* me = nullptr;
  std::vector<const VehicleSnapshot*> others;
  others.reserve(vehicles.size());
  for (const auto& v : vehicles) {
    if (v.id == self) { me = &v; continue; }
    if (v.mode == VehicleMode::kFailsafe && is_constrained(formation, v.id)) ++out.neighbours_lost;
    others.push_back(&v);
  }
  if (me) fly(*me, others, formation, goal, obstacles, config, out);
  return out;
}

AgentCycleResult agent_cycle(VehicleId self, const SwarmNeighbourhood& swarm, const LocalFormation& formation,
                             const std::optional<Vec2>& goal, const std::vector<Obstacle>& obstacles,
                             const ControllerConfig& config) {
  AgentCycleResult out;
  const std::vector<VehicleSnapshot>& vehicles = swarm.vehicles();
  std::vector<std::size_t> relevant;
  // Formation neighbours: the edges (pull, or lost and counted) and the bending rows.
  for (std::size_t e = 0; e < formation.constrained.size(); ++e) {
    if (e > 0 && formation.constrained[e].id == formation.constrained[e - 1].id) continue;
    const std::size_t first = relevant.size();
    swarm.indices_of(formation.constrained[e].id, relevant);
    for (std::size_t k = first; k < relevant.size(); ++k)
      if (vehicles[relevant[k]].id != self && vehicles[relevant[k]].mode == VehicleMode::kFailsafe) ++out.neighbours_lost;
  }
  std::vector<std::size_t> mine;
  swarm.indices_of(self, mine);
  if (mine.empty()) return out;
  const VehicleSnapshot& me = vehicles[mine.back()];
  if (!formation.bending.empty() && !formation.is_leader)
    for (const BendingTriple& t : formation.bending)
      for (VehicleId id : {t.m, t.j, t.k}) swarm.indices_of(id, relevant);
  // Within reach: the avoidance term (zero at or beyond its distance) and the
  // safety layer (safety_search_radius at the largest closing speed possible).
  const Vec2 position = me.state.position.head<2>();
  swarm.near(position, formation.collision_avoidance_distance, relevant);
  if (config.safety.enabled)
    swarm.near(position, safety_search_radius(config.safety, planar_speed(me) + swarm.max_planar_speed()), relevant);
  std::sort(relevant.begin(), relevant.end());
  relevant.erase(std::unique(relevant.begin(), relevant.end()), relevant.end());
  std::vector<const VehicleSnapshot*> others;
  others.reserve(relevant.size());
  for (std::size_t i : relevant)
    if (vehicles[i].id != self) others.push_back(&vehicles[i]);
  fly(me, others, formation, goal, obstacles, config, out);
  return out;
}

}  // namespace swarm
