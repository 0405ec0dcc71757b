#include "core/neighbour_faults.hpp"

#include <algorithm>

#include "core/constants.hpp"

namespace swarm {

NeighbourFaults::NeighbourFaults(const LinkFaultSpec& network, VehicleId receiver, double period_s, double input_timeout_s)
    : links_(network, LinkDirection::kState, period_s, std::max<std::uint64_t>(1, input_timeout_ticks(period_s, input_timeout_s))),
      receiver_(receiver),
      period_s_(period_s),
      input_timeout_s_(input_timeout_s) {}

bool NeighbourFaults::within_timeout(std::uint64_t state_tick) const {
  return state_tick >= view_tick_ || static_cast<double>(view_tick_ - state_tick) * period_s_ <= input_timeout_s_ + kTimeEpsilon_s;
}

void NeighbourFaults::receive(double now_s, std::uint64_t view_tick, const std::vector<NeighbourEntry>& entries) {
  view_tick_ = std::max(view_tick_, view_tick);
  latest_senders_.clear();
  for (const NeighbourEntry& e : entries) {
    const VehicleId j = e.vehicle.id;
    latest_senders_.push_back(j);
    Sender& sender = senders_[j];
    if (!links_.faulted(receiver_, j)) {
      sender.in_flight.push_back({now_s, e});
      continue;
    }
    const PerLinkFaults::Fate fate = links_.fate(receiver_, j, e.state_tick);
    if (fate.lost) continue;
    const double delay_s = (fate.arrival - static_cast<double>(e.state_tick)) * period_s_;
    sender.in_flight.push_back({now_s + delay_s, e});
  }
  // A sender no longer needed is forgotten once nothing of it is in flight or
  // within the input timeout (needed again sooner, what it delivered counts).
  for (auto it = senders_.begin(); it != senders_.end();) {
    const Sender& s = it->second;
    const bool needed = std::binary_search(latest_senders_.begin(), latest_senders_.end(), it->first);
    const bool useful = !s.in_flight.empty() || (s.has_held && within_timeout(s.held.state_tick));
    it = !needed && !useful ? senders_.erase(it) : std::next(it);
  }
}

std::uint32_t NeighbourFaults::act_on(double now_s, std::vector<NeighbourEntry>& out) {
  out.clear();
  std::uint32_t stale = 0;
  for (auto& entry : senders_) {
    Sender& sender = entry.second;  // a plain reference: C++17 lambdas cannot capture structured bindings
    // Delivered by now: newest wins, an older one arriving late is discarded.
    for (const Pending& p : sender.in_flight)
      if (p.usable_s <= now_s + kTimeEpsilon_s && (!sender.has_held || p.entry.state_tick > sender.held.state_tick)) {
        sender.held = p.entry;
        sender.has_held = true;
      }
    sender.in_flight.erase(std::remove_if(sender.in_flight.begin(), sender.in_flight.end(),
                                          [&](const Pending& p) {
                                            return p.usable_s <= now_s + kTimeEpsilon_s ||
                                                   (sender.has_held && p.entry.state_tick <= sender.held.state_tick);
                                          }),
                           sender.in_flight.end());
  }
  for (VehicleId id : latest_senders_) {
    const Sender& sender = senders_[id];
    if (sender.has_held && within_timeout(sender.held.state_tick)) out.push_back(sender.held);
    else ++stale;
  }
  return stale;
}

}  // namespace swarm
