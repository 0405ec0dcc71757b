#include "core/agent_views.hpp"

#include <algorithm>
#include <cmath>

#include "core/constants.hpp"

namespace swarm {
namespace {

bool by_id(const VehicleSnapshot& a, const VehicleSnapshot& b) { return a.id < b.id; }

}  // namespace

std::uint64_t input_timeout_ticks(double period_s, double input_timeout_s) {
  if (!(period_s > 0.0) || !(input_timeout_s >= 0.0)) return 0;
  return static_cast<std::uint64_t>(std::floor((input_timeout_s + kTimeEpsilon_s) / period_s)) + 1;
}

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

ViewBuilder::ViewBuilder(const ControlLaw& law, const ControllerConfig& config, const LinkFaultSpec& network,
                         double period_s, double input_timeout_s)
    : law_(law),
      config_(config),
      period_s_(period_s),
      input_timeout_s_(input_timeout_s),
      network_(network, LinkDirection::kState, period_s, input_timeout_ticks(period_s, input_timeout_s)) {}

bool ViewBuilder::within_timeout(std::uint64_t state_tick, std::uint64_t k) const {
  return static_cast<double>(k - state_tick) * period_s_ <= input_timeout_s_ + kTimeEpsilon_s;
}

void ViewBuilder::add_tick(std::uint64_t k, const std::vector<VehicleSnapshot>& states) {
  neighbourhood_.reset();  // it refers to the states of the tick it was built on
  history_.push_back({k, states});
  // Only a faulted link reaches back; what is older than the input timeout is never acted on.
  while (history_.size() > 1 && (!network_.enabled() || !within_timeout(history_.front().tick, k))) history_.pop_front();
  neighbourhood_.emplace(history_.back().states, config_);
}

const VehicleSnapshot* ViewBuilder::state_at(const Tick& tick, VehicleId id) const {
  const auto it = std::lower_bound(tick.states.begin(), tick.states.end(), VehicleSnapshot{id, {}, {}}, by_id);
  return it != tick.states.end() && it->id == id ? &*it : nullptr;
}

void ViewBuilder::view_for(VehicleId self, const LocalFormation& formation, VehicleView& out) {
  out.self = self;
  out.neighbours.clear();
  out.neighbours_stale = 0;
  out.has_own = false;
  if (history_.empty()) return;
  const Tick& now = history_.back();
  const std::uint64_t k = now.tick;
  out.tick = k;
  std::vector<std::size_t> mine;
  neighbourhood_->indices_of(self, mine);
  if (!mine.empty()) {
    out.has_own = true;
    out.own = now.states[mine.back()];
  }
  law_.needed_vehicles(self, *neighbourhood_, formation, needed_);
  out.neighbours.reserve(needed_.size());
  for (std::size_t index : needed_) {
    const VehicleSnapshot& truth = now.states[index];
    if (truth.id == self) continue;
    if (!network_.faulted(self, truth.id)) {
      out.neighbours.push_back({truth, k});
      continue;
    }
    if (network_.fate(self, truth.id, k).lost) ++states_lost_;
    // Newest wins: the latest tick whose sample has arrived by k.
    bool found = false;
    for (auto it = history_.rbegin(); it != history_.rend() && within_timeout(it->tick, k); ++it) {
      const PerLinkFaults::Fate fate = network_.fate(self, truth.id, it->tick);
      if (fate.lost || PerLinkFaults::arrival_tick(fate.arrival) > k) continue;
      const VehicleSnapshot* sent = it->tick == k ? &truth : state_at(*it, truth.id);
      if (!sent) continue;  // not in the swarm at that tick
      out.neighbours.push_back({*sent, it->tick});
      found = true;
      break;
    }
    if (!found) ++out.neighbours_stale;
  }
  std::stable_sort(out.neighbours.begin(), out.neighbours.end(),
                   [](const NeighbourEntry& a, const NeighbourEntry& b) { return a.vehicle.id < b.vehicle.id; });
  neighbours_stale_ += out.neighbours_stale;
}

}  // namespace swarm
