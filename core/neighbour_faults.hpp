#pragma once
// Per-link network faults in wall time, applied by the receiving agent: the
// realtime counterpart of ViewBuilder's simulated-time links
// (core/agent_views.hpp). A realtime agent receives its view over the real
// network; this decides, per neighbour entry, what a faulted link j -> i
// would have delivered: the entry of state tick t from sender j is lost or
// delayed by the fate PerLinkFaults gives the sample (seed, kState, i, j, t)
// (the same samples are lost as in a lockstep run with the same spec), and
// becomes usable at its receipt time + that delay. At any wall time the agent
// acts on, for every sender of the latest view, the newest entry usable by
// then (newest wins), unless it is older than the input timeout (counted in
// state ticks behind the latest view's tick, as in lockstep): then the sender
// is left out and counted stale. Own state never passes through here.
#include <cstdint>
#include <map>
#include <vector>

#include "core/agent_views.hpp"
#include "core/link_faults.hpp"

namespace swarm {

class NeighbourFaults {
 public:
  NeighbourFaults(const LinkFaultSpec& network, VehicleId receiver, double period_s, double input_timeout_s);
  bool enabled() const { return links_.enabled(); }
  // A view of tick `view_tick` received at `now_s` (any monotonic clock, s,
  // non-decreasing) with these neighbour entries (ascending id).
  void receive(double now_s, std::uint64_t view_tick, const std::vector<NeighbourEntry>& entries);
  // The entries to act on at `now_s` (>= the last receipt), ascending id;
  // returns how many senders of the latest view were left out.
  std::uint32_t act_on(double now_s, std::vector<NeighbourEntry>& out);

 private:
  struct Pending {
    double usable_s;
    NeighbourEntry entry;
  };
  struct Sender {
    std::vector<Pending> in_flight;  // not usable yet
    bool has_held = false;
    NeighbourEntry held;             // the newest usable one
  };
  bool within_timeout(std::uint64_t state_tick) const;

  PerLinkFaults links_;
  VehicleId receiver_;
  double period_s_;
  double input_timeout_s_;
  std::uint64_t view_tick_ = 0;
  std::vector<VehicleId> latest_senders_;  // of the latest view, ascending
  std::map<VehicleId, Sender> senders_;
};

}  // namespace swarm
