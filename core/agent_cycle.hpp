#pragma once
// What one agent computes per cycle, from what it has received, under the
// paper's law. The agent process, the in-process runner and the campaign call
// it through the law seam (core/control_law.hpp: PaperLaw), which also holds
// the other laws.
#include <optional>
#include <utility>
#include <vector>

#include "core/formation_controller.hpp"
#include "core/spatial_grid.hpp"
#include "core/vehicle_mode.hpp"
#include "core/vehicle_snapshot.hpp"

namespace swarm {

struct AgentCycleResult {
  QuadInput command;
  ForceBreakdown forces;
  std::uint32_t neighbours_lost = 0;  // constrained neighbours in failsafe, only avoided
  bool self_found = false;            // false: no state for this vehicle; command is zero
};

// One swarm state indexed for the agents that act on it: a planar grid over
// the vehicles and their ids, built once per state (O(N log N)), so that each
// agent's cycle looks only at the vehicles its law can be moved by instead of
// all N. Keeps a reference to `vehicles`, which must outlive it unchanged.
class SwarmNeighbourhood {
 public:
  // `config` sets the grid's cell (the safety layer's range).
  SwarmNeighbourhood(const std::vector<VehicleSnapshot>& vehicles, const ControllerConfig& config);

  const std::vector<VehicleSnapshot>& vehicles() const { return vehicles_; }
  // Appends the indices of the vehicles with this id (ascending).
  void indices_of(VehicleId id, std::vector<std::size_t>& out) const;
  // Appends, ascending, the index of every vehicle within `radius` (planar) of `centre`, and maybe others.
  void near(const Vec2& centre, double radius, std::vector<std::size_t>& out) const {
    grid_.candidates(centre, radius, out);
  }
  // The largest planar speed in the state, m/s (NaN if any is not finite).
  double max_planar_speed() const { return max_planar_speed_; }
  // The safety layer it was built for (config.safety).
  const SafetyFilterParams& safety() const { return safety_; }

 private:
  const std::vector<VehicleSnapshot>& vehicles_;
  SafetyFilterParams safety_;
  PlanarGrid grid_;
  std::vector<std::pair<VehicleId, std::size_t>> by_id_;  // sorted
  double max_planar_speed_ = 0.0;
};

// The vehicles near `me` in `swarm` that a law can be moved by, as indices
// into swarm.vehicles(), ascending, `me`'s id excluded: `interaction` gets
// those closer (planar) than `interaction_m` (NaN distances too), `safety`
// those the safety layer may take in (safety_search_radius for the pair's
// closing speed, the sum of their planar speeds: core/safety_filter.hpp).
// Both are appended to.
void vehicles_within_reach(const VehicleSnapshot& me, const SwarmNeighbourhood& swarm, double interaction_m,
                           std::vector<std::size_t>& interaction, std::vector<std::size_t>& safety);

// Every vehicle the paper's law at `self` looks at in `swarm`: what the grid
// overload of agent_cycle flies on, and PaperLaw::needed_vehicles.
struct PaperLawReach {
  bool self_found = false;
  std::size_t self_index = 0;  // into swarm.vehicles(): the last with self's id
  // Eq. (26)'s vehicles, ascending, unique, self excluded: the formation
  // neighbours (edges, bending rows when not the leader) and the vehicles
  // within the avoidance distance.
  std::vector<std::size_t> potential;
  std::vector<std::size_t> safety;     // the safety layer's, ascending (vehicles_within_reach)
  std::uint32_t neighbours_lost = 0;   // constrained neighbours in failsafe (counted even without self)
};
void paper_law_reach(VehicleId self, const SwarmNeighbourhood& swarm, const LocalFormation& formation, PaperLawReach& out);

// The paper's law. `vehicles` holds every vehicle of the latest swarm state,
// `self` among them. config.law is not read: this is the paper's law whatever it names.
// Every vehicle is looked at: O(N) per agent, the cost of one agent alone.
AgentCycleResult agent_cycle(VehicleId self, const std::vector<VehicleSnapshot>& vehicles,
                             const LocalFormation& formation, const std::optional<Vec2>& goal,
                             const std::vector<Obstacle>& obstacles, const ControllerConfig& config);

// The same result, bit for bit, looking only at the vehicles that can move
// it: the formation neighbours (edges, bending rows), the vehicles within the
// avoidance distance, and those the safety layer may take in (its range, plus
// how far a pair closing at the swarm's top speed comes within the lookahead
// and its braking distance: core/safety_filter.hpp). For many agents of one state.
AgentCycleResult agent_cycle(VehicleId self, const SwarmNeighbourhood& swarm, const LocalFormation& formation,
                             const std::optional<Vec2>& goal, const std::vector<Obstacle>& obstacles,
                             const ControllerConfig& config);

}  // namespace swarm
