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
      safety_(config.safety),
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

void vehicles_within_reach(const VehicleSnapshot& me, const SwarmNeighbourhood& swarm, double interaction_m,
                           std::vector<std::size_t>& interaction, std::vector<std::size_t>& safety) {
  // The grid's candidates within the larger of the interaction distance and
  // the safety layer's reach at the swarm's top speed; then each pair's own test.
  const std::vector<VehicleSnapshot>& vehicles = swarm.vehicles();
  const Vec2 position = me.state.position.head<2>();
  const double own_speed = planar_speed(me);
  const SafetyFilterParams& params = swarm.safety();
  const bool safety_on = params.enabled;
  const double reach =
      std::max(interaction_m, safety_on ? safety_search_radius(params, own_speed + swarm.max_planar_speed()) : 0.0);
  std::vector<std::size_t> near;
  swarm.near(position, reach, near);
  for (std::size_t i : near) {
    const VehicleSnapshot& v = vehicles[i];
    if (v.id == me.id) continue;
    const double distance = (v.state.position.head<2>() - position).norm();
    if (!(distance >= interaction_m)) interaction.push_back(i);
    if (safety_on && !(distance > safety_search_radius(params, own_speed + planar_speed(v)))) safety.push_back(i);
  }
}

void paper_law_reach(VehicleId self, const SwarmNeighbourhood& swarm, const LocalFormation& formation, PaperLawReach& out) {
  out = PaperLawReach{};
  const std::vector<VehicleSnapshot>& vehicles = swarm.vehicles();
  std::vector<std::size_t>& potential = out.potential;
  // Formation neighbours: the edges (pull, or lost and counted) and the bending rows.
  for (std::size_t e = 0; e < formation.constrained.size(); ++e) {
    if (e > 0 && formation.constrained[e].id == formation.constrained[e - 1].id) continue;
    const std::size_t first = potential.size();
    swarm.indices_of(formation.constrained[e].id, potential);
    for (std::size_t k = first; k < potential.size(); ++k)
      if (vehicles[potential[k]].id != self && vehicles[potential[k]].mode == VehicleMode::kFailsafe) ++out.neighbours_lost;
  }
  std::vector<std::size_t> mine;
  swarm.indices_of(self, mine);
  if (mine.empty()) {
    potential.clear();
    return;
  }
  out.self_found = true;
  out.self_index = mine.back();
  const VehicleSnapshot& me = vehicles[out.self_index];
  if (!formation.bending.empty() && !formation.is_leader)
    for (const BendingTriple& t : formation.bending)
      for (VehicleId id : {t.m, t.j, t.k}) swarm.indices_of(id, potential);
  // Within reach: the avoidance term (zero at or beyond its distance, the same
  // test as avoidance_force) and the safety layer.
  vehicles_within_reach(me, swarm, formation.collision_avoidance_distance, potential, out.safety);
  std::sort(potential.begin(), potential.end());
  potential.erase(std::unique(potential.begin(), potential.end()), potential.end());
  potential.erase(std::remove_if(potential.begin(), potential.end(), [&](std::size_t i) { return vehicles[i].id == self; }),
                  potential.end());
}

AgentCycleResult agent_cycle(VehicleId self, const SwarmNeighbourhood& swarm, const LocalFormation& formation,
                             const std::optional<Vec2>& goal, const std::vector<Obstacle>& obstacles,
                             const ControllerConfig& config) {
  AgentCycleResult out;
  PaperLawReach reach;
  paper_law_reach(self, swarm, formation, reach);
  out.neighbours_lost = reach.neighbours_lost;
  if (!reach.self_found) return out;
  const std::vector<VehicleSnapshot>& vehicles = swarm.vehicles();
  const auto pointers = [&](const std::vector<std::size_t>& indices) {
    std::vector<const VehicleSnapshot*> out_pointers;
    out_pointers.reserve(indices.size());
    for (std::size_t i : indices) out_pointers.push_back(&vehicles[i]);
    return out_pointers;
  };
  fly(vehicles[reach.self_index], pointers(reach.potential), pointers(reach.safety), formation, goal, obstacles, config, out);
  return out;
}

}  // namespace swarm
