#pragma once
// The control-law seam: what an agent knows at one tick in, the vehicle's
// command (and the diagnostics its status carries) out. The agent process,
// the in-process runner and the campaign call a law only through this
// interface, so a law written against it flies in all three.
//
// A law is const: its parameters come from the scenario once; the agent's
// inputs are the only thing that changes between calls. The safety layer
// (core/safety_filter.hpp) and the paper's position, altitude and yaw loops
// are free functions every law may call (apply_safety_layer below,
// position_control in core/formation_controller.hpp).
#include <memory>
#include <optional>
#include <vector>

#include "core/agent_cycle.hpp"

namespace swarm {

// What the agent knows at a tick. `vehicles` holds every vehicle of the swarm
// state it received (self among them; a vehicle in failsafe has lost its
// agent); formation, goal and obstacles are its copy of the mission.
struct AgentView {
  VehicleId self = 0;
  const std::vector<VehicleSnapshot>& vehicles;
  const LocalFormation& formation;
  const std::optional<Vec2>& goal;
  const std::vector<Obstacle>& obstacles;
  // `vehicles` indexed by a spatial grid (core/agent_cycle.hpp), built once
  // per state for every agent acting on it; null: a law looks at every vehicle.
  // A law's result must not depend on whether it is given.
  const SwarmNeighbourhood* neighbourhood = nullptr;
};

class ControlLaw {
 public:
  virtual ~ControlLaw() = default;
  // The command for view.self. self_found = false (and a zero command) when
  // the view holds no state for it.
  virtual AgentCycleResult compute(const AgentView& view) const = 0;
  // The vehicles of `swarm` other than `self` that compute() for self can
  // depend on, given every vehicle of the state: `indices_out` is replaced by
  // their indices into swarm.vehicles(), ascending. An agent's view holds
  // exactly these (core/agent_views.hpp), so compute() on the view gives the
  // result it gives on the whole state. The default is the paper's law's set
  // (paper_law_reach, with the safety layer swarm.safety()): the formation
  // neighbours, the vehicles within the avoidance distance and those within
  // the safety layer's reach; a law that reads other vehicles must override it.
  virtual void needed_vehicles(VehicleId self, const SwarmNeighbourhood& swarm, const LocalFormation& formation,
                               std::vector<std::size_t>& indices_out) const;
};

// The paper's law: eq. (26) with the bending term, the safety layer, then
// (27), (28), (49), (57). Exactly agent_cycle().
class PaperLaw final : public ControlLaw {
 public:
  explicit PaperLaw(const ControllerConfig& config) : config_(config) {}
  AgentCycleResult compute(const AgentView& view) const override;
  // paper_law_reach: both of its sets (what the grid overload of agent_cycle looks at).
  void needed_vehicles(VehicleId self, const SwarmNeighbourhood& swarm, const LocalFormation& formation,
                       std::vector<std::size_t>& indices_out) const override;

 private:
  const ControllerConfig config_;
};

// Olfati-Saber's flocking (core/flocking.hpp, docs/laws.md): u_i of the
// alpha-lattice, consensus, beta-agent and gamma terms, flown as the paper's
// force F_i = displacement_per_acceleration u_i through the safety layer and
// (27), (28), (49), (57). Ignores the formation's edges and leader: the
// flock's shape is the alpha-lattice of side controller.flocking.lattice_distance_m.
class FlockingLaw final : public ControlLaw {
 public:
  explicit FlockingLaw(const ControllerConfig& config) : config_(config) {}
  AgentCycleResult compute(const AgentView& view) const override;
  // The vehicles within the interaction range r = range_ratio d (the lattice
  // neighbours N_i) and within the safety layer's reach.
  void needed_vehicles(VehicleId self, const SwarmNeighbourhood& swarm, const LocalFormation& formation,
                       std::vector<std::size_t>& indices_out) const override;

 private:
  const ControllerConfig config_;
};

// The law the scenario's controller.law names, with its parameters.
std::unique_ptr<const ControlLaw> make_law(const ControllerConfig& config);

// The safety layer between any law's force and the position loop: filters
// forces.total (core/safety_filter.hpp), records what it added in
// forces.safety and forces.safety_active. Vehicles other than `self` in
// `vehicles` are the neighbours; only active ones take a share.
void apply_safety_layer(VehicleId self, const VehicleSnapshot& me, const std::vector<VehicleSnapshot>& vehicles,
                        const std::vector<Obstacle>& obstacles, const ControllerConfig& config, ForceBreakdown& forces);
// The same with the neighbours given (self excluded), in the state's order.
void apply_safety_layer(const VehicleSnapshot& me, const std::vector<const VehicleSnapshot*>& neighbours,
                        const std::vector<Obstacle>& obstacles, const ControllerConfig& config, ForceBreakdown& forces);

// The vehicle of `self` in `vehicles`, or nullptr.
const VehicleSnapshot* find_snapshot(VehicleId self, const std::vector<VehicleSnapshot>& vehicles);

}  // namespace swarm
