// TEMPORARY stand-in for the view builder (core/agent_views.hpp) so that the
// DDS processes can be built and tested before the real one lands: every
// other vehicle is a neighbour at the view's own tick, no network faults, no
// ControlLaw::needed_vehicles. The real builder replaces this file.
#include "core/agent_views.hpp"

#include <map>
#include <mutex>

namespace swarm {
namespace {

// The header declares no members for the stand-in; its states live here, by builder.
std::mutex states_mutex;
struct LatestTick {
  std::uint64_t tick = 0;
  std::vector<VehicleSnapshot> states;
};
std::map<const ViewBuilder*, LatestTick> latest_states;

}  // namespace

void view_vehicles(const VehicleView& view, std::vector<VehicleSnapshot>& out) {
  out.clear();
  out.reserve(view.neighbours.size() + 1);
  bool own_placed = !view.has_own;
  for (const NeighbourEntry& n : view.neighbours) {
    if (!own_placed && view.own.id < n.vehicle.id) {
      out.push_back(view.own);
      own_placed = true;
    }
    out.push_back(n.vehicle);
  }
  if (!own_placed) out.push_back(view.own);
}

ViewBuilder::ViewBuilder(const ControlLaw&, const ControllerConfig&, const LinkFaultSpec&, double, double) {}

void ViewBuilder::add_tick(std::uint64_t k, const std::vector<VehicleSnapshot>& states) {
  std::lock_guard<std::mutex> lock(states_mutex);
  latest_states[this] = {k, states};
}

void ViewBuilder::view_for(VehicleId self, const LocalFormation&, VehicleView& out) {
  std::lock_guard<std::mutex> lock(states_mutex);
  const LatestTick& held = latest_states[this];
  out.self = self;
  out.tick = held.tick;
  out.has_own = false;
  out.neighbours.clear();
  out.neighbours_stale = 0;
  for (const VehicleSnapshot& v : held.states) {
    if (v.id == self) {
      out.own = v;
      out.has_own = true;
    } else {
      out.neighbours.push_back({v, held.tick});
    }
  }
}

}  // namespace swarm
