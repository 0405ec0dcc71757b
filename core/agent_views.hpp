#pragma once
// Per-agent views: what one vehicle's agent acts on at a tick.
//
// A vehicle's own state is onboard data (its autopilot): it is this tick's
// state and the network fault model never touches it. The other vehicles'
// states are network data: the view holds exactly the vehicles the law needs
// (ControlLaw::needed_vehicles), each possibly from an earlier tick when its
// link j -> i is delayed or lossy (core/link_faults.hpp). The same builder
// serves sim_world (which publishes each view on its vehicle's topic) and the
// in-process runner, so a lockstep run stays bit-identical to the in-process
// reference.
#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

#include "core/agent_cycle.hpp"
#include "core/control_law.hpp"
#include "core/link_faults.hpp"

namespace swarm {

// Another vehicle's state as it reached this agent over the network.
struct NeighbourEntry {
  VehicleSnapshot vehicle;
  std::uint64_t state_tick = 0;  // the tick this state is from (<= the view's tick)
};

struct VehicleView {
  VehicleId self = 0;
  std::uint64_t tick = 0;
  bool has_own = false;                    // false: self is not in the tick's states
  VehicleSnapshot own;                     // onboard: this tick's state, never faulted
  std::vector<NeighbourEntry> neighbours;  // ascending id, self excluded
  std::uint32_t neighbours_stale = 0;      // needed, but nothing within the input timeout: left out
};

// How many ticks back a state can still be acted on, + 1: a state of tick t
// is acted on at tick k while (k - t) T <= input timeout (the world's slack
// included, as classify_agent_input). 0 for a non-positive period.
std::uint64_t input_timeout_ticks(double period_s, double input_timeout_s);

// The law's `vehicles` input from a view: own state and neighbours, ascending id.
void view_vehicles(const VehicleView& view, std::vector<VehicleSnapshot>& out);

// Builds every agent's view, tick by tick. Keeps the states of the last ticks
// a faulted link can still deliver (bounded by the input timeout).
//
// The view of i at tick k: i's own state of tick k; then, for every vehicle j
// that law.needed_vehicles selects on tick k's states (the truth), the newest
// state of j that has arrived over the link j -> i by tick k: the sample of
// tick t arrives at t + delay / T and is acted on at the first tick boundary
// at or after that (core/link_faults.hpp), unless it was lost; a state older
// than the input timeout is not acted on, so a j with none newer is left out
// and counted in neighbours_stale. A fault-free link gives j's state of tick k.
// Link fates are PerLinkFaults': a pure function of (seed, receiver, sender,
// tick), whichever views are asked for.
class ViewBuilder {
 public:
  // `network` faults act per link j -> i on the neighbour entries; a disabled
  // spec gives every neighbour at the view's own tick.
  ViewBuilder(const ControlLaw& law, const ControllerConfig& config, const LinkFaultSpec& network,
              double period_s, double input_timeout_s);
  // Tick k's states, every vehicle, ascending id. Once per tick, in tick order,
  // before the views of tick k.
  void add_tick(std::uint64_t k, const std::vector<VehicleSnapshot>& states);
  // The view of `self` at the latest added tick; `formation` is self's local formation.
  void view_for(VehicleId self, const LocalFormation& formation, VehicleView& out);

  // Over every view built: needed neighbours whose sample of the view's own
  // tick was lost on their link, and needed neighbours left out.
  std::uint64_t states_lost() const { return states_lost_; }
  std::uint64_t neighbours_stale() const { return neighbours_stale_; }
  // Ticks of states held (at most the input timeout's worth + 1).
  std::size_t ticks_held() const { return history_.size(); }

 private:
  struct Tick {
    std::uint64_t tick;
    std::vector<VehicleSnapshot> states;
  };
  const VehicleSnapshot* state_at(const Tick& tick, VehicleId id) const;
  bool within_timeout(std::uint64_t state_tick, std::uint64_t k) const;

  const ControlLaw& law_;
  const ControllerConfig config_;
  double period_s_;
  double input_timeout_s_;
  PerLinkFaults network_;
  std::deque<Tick> history_;                        // oldest first; back(): the latest tick
  std::optional<SwarmNeighbourhood> neighbourhood_;  // over history_.back().states
  std::vector<std::size_t> needed_;                  // scratch
  std::uint64_t states_lost_ = 0;
  std::uint64_t neighbours_stale_ = 0;
};

}  // namespace swarm
