#include "core/agent_cycle.hpp"

#include <algorithm>
#include <cmath>

#include "core/control_law.hpp"

namespace swarm {
namespace {

bool is_constrained(const LocalFormation& formation, VehicleId id) {
  return std::binary_search(formation.constrained.begin(), formation.constrained.end(), ConstrainedNeighbour{id, 0.0, 0.0},
                            [](const auto& a, const auto& b) { return a.id < b.id; });
}

// Eq. (26), the safety layer and the position loop for `me`. `law`: the
// vehicles the potential field can be moved by, `safety`: those the safety
// layer may take in; both self excluded and in the state's order (the sums
// run in that order). Every vehicle of the state in both is the definition;
// leaving out one that adds exactly zero changes nothing.
void fly(const VehicleSnapshot& me, const std::vector<const VehicleSnapshot*>& law,
         const std::vector<const VehicleSnapshot*>& safety, const LocalFormation& formation,
         const std::optional<Vec2>& goal, const std::vector<Obstacle>& obstacles, const ControllerConfig& config,
         AgentCycleResult& out) {
  std::vector<Neighbour> neighbours;
  neighbours.reserve(law.size());
  // A vehicle in failsafe has lost its agent: avoid it, do not pull on it.
  for (const VehicleSnapshot* v : law) neighbours.push_back({v->id, v->state.position.head<2>(), v->mode != VehicleMode::kFailsafe});
  out.self_found = true;
  const Vec2 position = me.state.position.head<2>();
  out.forces = total_force(position, neighbours, formation, goal, obstacles, config.obstacle);
  apply_safety_layer(me, safety, obstacles, config, out.forces);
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
  if (me) fly(*me, others, others, formation, goal, obstacles, config, out);
  return out;
}

AgentCycleResult agent_cycle(VehicleId self, const SwarmNeighbourhood& swarm, const LocalFormation& formation,
                             const std::optional<Vec2>& goal, const std::vector<Obstacle>& obstacles,
                             const ControllerConfig& config) {
  AgentCycleResult out;
  const std::vector<VehicleSnapshot>& vehicles = swarm.vehicles();
  std::vector<std::size_t> law_indices;
  // Formation neighbours: the edges (pull, or lost and counted) and the bending rows.
  for (std::size_t e = 0; e < formation.constrained.size(); ++e) {
    if (e > 0 && formation.constrained[e].id == formation.constrained[e - 1].id) continue;
    const std::size_t first = law_indices.size();
    swarm.indices_of(formation.constrained[e].id, law_indices);
    for (std::size_t k = first; k < law_indices.size(); ++k)
      if (vehicles[law_indices[k]].id != self && vehicles[law_indices[k]].mode == VehicleMode::kFailsafe) ++out.neighbours_lost;
  }
  std::vector<std::size_t> mine;
  swarm.indices_of(self, mine);
  if (mine.empty()) return out;
  const VehicleSnapshot& me = vehicles[mine.back()];
  if (!formation.bending.empty() && !formation.is_leader)
    for (const BendingTriple& t : formation.bending)
      for (VehicleId id : {t.m, t.j, t.k}) swarm.indices_of(id, law_indices);
  // Within reach: the avoidance term (zero at or beyond its distance, the same
  // test as avoidance_force) and the safety layer (safety_search_radius for
  // this pair's largest closing speed, below that of the swarm's fastest).
  const Vec2 position = me.state.position.head<2>();
  const double avoidance = formation.collision_avoidance_distance;
  const double own_speed = planar_speed(me);
  const bool safety = config.safety.enabled;
  const double reach = std::max(avoidance, safety ? safety_search_radius(config.safety, own_speed + swarm.max_planar_speed()) : 0.0);
  std::vector<std::size_t> near;
  swarm.near(position, reach, near);
  std::vector<const VehicleSnapshot*> safety_vehicles;
  safety_vehicles.reserve(near.size());
  for (std::size_t i : near) {
    const VehicleSnapshot& v = vehicles[i];
    if (v.id == self) continue;
    const double distance = (v.state.position.head<2>() - position).norm();
    if (!(distance >= avoidance)) law_indices.push_back(i);
    if (safety && !(distance > safety_search_radius(config.safety, own_speed + planar_speed(v)))) safety_vehicles.push_back(&v);
  }
  std::sort(law_indices.begin(), law_indices.end());
  law_indices.erase(std::unique(law_indices.begin(), law_indices.end()), law_indices.end());
  std::vector<const VehicleSnapshot*> law;
  law.reserve(law_indices.size());
  for (std::size_t i : law_indices)
    if (vehicles[i].id != self) law.push_back(&vehicles[i]);
  fly(me, law, safety_vehicles, formation, goal, obstacles, config, out);
  return out;
}

}  // namespace swarm
