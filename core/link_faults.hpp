#pragma once
// Latency and loss in simulated time: the fault model of a lockstep run.
//
// The on-the-wire fault layer (dds/fault_injection) delays and drops real
// datagrams, so in lockstep, where the simulator waits for every answer and
// resends lost states, it only slows the wall clock. This model instead
// decides, per vehicle link and per sample, from seeded RNG streams, WHICH
// tick's states an agent acts on at tick k and AT WHICH tick the command it
// answered takes effect. The lockstep handshake is untouched (every agent
// still answers every tick), so a run stays deterministic and fast, and the
// same model drives sim_world (a thin adapter) and the in-process runner.
//
// Time is counted in ticks of the state period T (the lockstep step). A
// sample sent at tick j with one-way delay d arrives at a = j + d / T. As in
// realtime, where the simulator integrates [k, k+1) at wall time t_{k+1}
// with the commands that arrived by then:
//   - a state arriving in [k, k+1) is acted on at tick k (d < T costs nothing);
//   - the command computed from it (at time a) with delay d_c arrives at
//     a + d_c / T and takes effect at tick floor(a + d_c / T): total
//     sense-to-actuate floor((d + d_c) / T) ticks, as the wire layer gives.
// An arrival exactly on a tick boundary counts as just after it (realtime
// adds processing time). Newest wins in both directions: a late sample older
// than what the receiver already holds is discarded, as a best-effort DDS
// reader discards it.
//
// Loss: each sample is lost independently with probability `drop`
// (Bernoulli) and, with `burst`, whenever its send time falls in a loss burst
// of a Gilbert-Elliott channel: a two-state continuous-time Markov chain
// whose bad state loses everything, with exponential bad periods of mean
// burst_ms and a long-run fraction burst_fraction of the time in the bad
// state. The burst process is generated from its own stream by its sojourn
// times, so it does not depend on how often it is queried.
//
// Streams: every (direction, vehicle) link has its own generators seeded by
// splitmix64 from (seed, direction, vehicle id); each sample draws the same
// two numbers (drop, jitter) whatever the outcome, so a run is a pure
// function of the specs and seeds, independent of process or thread timing.
//
// Two paths. The network, neighbour j's state to agent i, is faulted per
// link j -> i (PerLinkFaults, used by core/agent_views.hpp's ViewBuilder): a
// vehicle's own state is onboard and never crosses it. The actuation path,
// agent i's command to its vehicle, is CommandLink per vehicle. StateLink
// faults one whole swarm state per receiving vehicle, own state included: the
// model before per-agent views, kept while sim_world still uses it.
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "core/formation.hpp"
#include "core/quadrotor_dynamics.hpp"

namespace swarm {

struct LinkFaultSpec {
  double delay_ms = 0.0;        // fixed one-way delay
  double jitter_ms = 0.0;       // + U[0, jitter] per sample
  double drop = 0.0;            // independent loss probability per sample, [0, 1]
  double burst_ms = 0.0;        // Gilbert-Elliott mean burst length, ms (0: no bursts)
  double burst_fraction = 0.0;  // long-run fraction of time in bursts, [0, 1)
  std::uint64_t seed = 1;
  std::vector<VehicleId> vehicles;  // the links it applies to (sorted); empty: every vehicle
  // Per-link network faults (PerLinkFaults): the senders j of the links
  // j -> i it applies to (sorted), `vehicles` naming the receivers i; empty: every sender.
  std::vector<VehicleId> senders;

  bool enabled() const {
    return delay_ms > 0.0 || jitter_ms > 0.0 || drop > 0.0 || (burst_ms > 0.0 && burst_fraction > 0.0);
  }
  bool applies_to(VehicleId id) const;
  // The link sender -> receiver: receiver in `vehicles` and sender in `senders`.
  bool applies_to_link(VehicleId receiver, VehicleId sender) const;
  // "delay=50,jitter=10,drop=0.2,burst=200@0.05,seed=7,vehicles=2,3,from=4-6"
  // (ms, ms, probability, mean burst ms @ fraction of time, seed, ids or
  // ranges like 2-4; ids after vehicles= or from= run to the next key).
  // Empty text: no faults.
  // Throws std::invalid_argument naming the bad item.
  static LinkFaultSpec parse(const std::string& text);
  std::string to_string() const;
};

enum class LinkDirection : std::uint32_t { kState = 1, kCommand = 2 };

// The fate of each sample sent on one link.
class LinkFaultProcess {
 public:
  LinkFaultProcess(const LinkFaultSpec& spec, LinkDirection direction, VehicleId vehicle);
  struct Fate {
    bool lost = false;
    double delay_ms = 0.0;
  };
  // A sample sent at simulated time t_s (non-decreasing across calls).
  Fate send(double t_s);
  bool in_burst(double t_s);  // advances the burst process to t_s

 private:
  LinkFaultSpec spec_;
  bool faulted_;
  std::mt19937_64 rng_;        // drop and jitter: two draws per sample
  std::mt19937_64 burst_rng_;  // the Gilbert-Elliott sojourn times
  bool bad_ = false;
  double next_switch_s_ = 0.0;
};

// Network faults per link j -> i (vehicle j's state as vehicle i's agent
// receives it; core/agent_views.hpp). Every sample's fate is a pure function
// of (seed, direction, receiver, sender, tick): its drop and jitter numbers
// come from splitmix64 of those (a counter-based generator), and each link's
// Gilbert-Elliott burst process is generated lazily from time 0 by its
// sojourn times, the n-th from splitmix64 of (seed, direction, receiver,
// sender, n). So a link's samples have the same fates whichever ticks and
// links are asked about, and in whatever order, as long as, per link, no tick
// is asked about after one more than `memory_ticks` later (the burst
// switches before that are forgotten).
class PerLinkFaults {
 public:
  PerLinkFaults(const LinkFaultSpec& spec, LinkDirection direction, double period_s, std::uint64_t memory_ticks);
  bool enabled() const { return enabled_; }
  bool faulted(VehicleId receiver, VehicleId sender) const {
    return enabled_ && spec_.applies_to_link(receiver, sender);
  }
  struct Fate {
    bool lost = false;
    double arrival = 0.0;  // ticks: the send tick + delay / T
  };
  // The sample of `tick` on receiver <- sender (a faulted link).
  Fate fate(VehicleId receiver, VehicleId sender, std::uint64_t tick);
  // The tick it is acted on (the first tick boundary at or after its arrival,
  // a boundary itself counting as just after: see above).
  static std::uint64_t arrival_tick(double arrival);
  std::size_t links_held() const { return links_.size(); }

 private:
  struct Burst {
    std::uint64_t link_hash = 0;
    std::deque<double> switches;  // s; the state flips at each
    bool bad_before = false;      // the state before switches.front()
    bool bad_after = false;       // the state after switches.back()
    double next_switch_s = 0.0;
    std::uint64_t next_sojourn = 0;
    std::uint64_t last_tick = 0;
  };
  Burst& link(VehicleId receiver, VehicleId sender, std::uint64_t tick);
  bool in_burst(Burst& burst, double t_s, double forget_before_s);

  LinkFaultSpec spec_;
  LinkDirection direction_;
  double period_s_;
  std::uint64_t memory_ticks_;
  bool enabled_;
  bool bursts_;
  std::map<std::pair<VehicleId, VehicleId>, Burst> links_;
  std::uint64_t latest_tick_ = 0;
};

// What an agent holds at a tick.
struct StateView {
  bool has_state = false;    // false: nothing has arrived yet
  std::uint64_t tick = 0;    // the tick whose states it acts on (<= the current tick)
  bool fresh = false;        // it arrived at this tick (else: nothing new)
  double phase = 0.0;        // when it arrived within the tick, [0, 1) of T
};

// States of one vehicle's link, simulator -> agent.
class StateLink {
 public:
  StateLink(const LinkFaultSpec& spec, VehicleId vehicle, double period_s);
  // The simulator publishes tick k (k = 0, 1, 2, ... once each): the view of tick k.
  StateView publish(std::uint64_t k);
  std::uint64_t lost() const { return lost_; }

 private:
  struct InFlight {
    std::uint64_t tick;
    double arrival;  // ticks
  };
  LinkFaultProcess process_;
  double period_s_;
  std::vector<InFlight> in_flight_;
  StateView held_;
  std::uint64_t lost_ = 0;
};

// Commands of one vehicle's link, agent -> simulator.
class CommandLink {
 public:
  CommandLink(const LinkFaultSpec& spec, VehicleId vehicle, double period_s);
  // The agent answered tick k with `command`, computed at `phase` of the tick.
  void send(std::uint64_t k, double phase, const QuadInput& command);
  // At tick m (non-decreasing): the command to apply now, if one newer than
  // the last applied has arrived; older ones arriving later are discarded.
  std::optional<QuadInput> due(std::uint64_t m);
  std::uint64_t lost() const { return lost_; }

 private:
  struct InFlight {
    std::uint64_t answered_tick;
    std::uint64_t effect_tick;
    QuadInput command;
  };
  LinkFaultProcess process_;
  double period_s_;
  std::vector<InFlight> in_flight_;
  bool applied_any_ = false;
  std::uint64_t applied_tick_ = 0;
  std::uint64_t lost_ = 0;
};

// What an agent does at tick k with the state it holds (the input-timeout
// logic of a realtime agent, in simulated time).
enum class AgentInput {
  kNone,      // nothing received yet: not commanding
  kFresh,     // a new state arrived: act on it
  kStale,     // nothing new, the held state is within the input timeout: act on it again
  kTimedOut,  // the held state is older than the input timeout: not commanding
};
AgentInput classify_agent_input(const StateView& view, std::uint64_t k, double period_s, double input_timeout_s);

struct LinkFaultCounters {
  std::uint64_t states_lost = 0;
  std::uint64_t commands_lost = 0;
  std::uint64_t commands_sent = 0;
  std::uint64_t commands_applied = 0;
  std::uint64_t answers_not_commanding = 0;  // kNone / kTimedOut ticks
  std::uint64_t neighbours_stale = 0;        // per-link views: needed neighbours left out (core/agent_views.hpp)
};

// Both directions for every vehicle of a run.
class SimulatedTimeFaults {
 public:
  SimulatedTimeFaults(const LinkFaultSpec& states, const LinkFaultSpec& commands,
                      const std::vector<VehicleId>& vehicles, double period_s);
  bool enabled() const { return enabled_; }
  // Call once per vehicle per tick, in tick order.
  StateView publish_state(VehicleId id, std::uint64_t k);
  void send_command(VehicleId id, std::uint64_t k, double phase, const QuadInput& command);
  void not_commanding(VehicleId) { ++counters_.answers_not_commanding; }
  std::optional<QuadInput> command_due(VehicleId id, std::uint64_t m);
  LinkFaultCounters counters() const;

 private:
  bool enabled_;
  std::map<VehicleId, StateLink> state_links_;
  std::map<VehicleId, CommandLink> command_links_;
  LinkFaultCounters counters_;
};

// A bounded history of the states an agent received, by tick: what a
// StateView refers to.
template <typename Snapshot>
class StateHistory {
 public:
  explicit StateHistory(std::size_t max_ticks = 4096) : max_ticks_(max_ticks) {}
  void add(std::uint64_t tick, Snapshot snapshot) {
    if (!entries_.empty() && tick <= entries_.back().first) return;  // retransmission or stale
    entries_.emplace_back(tick, std::move(snapshot));
    while (entries_.size() > max_ticks_) entries_.pop_front();
  }
  const Snapshot* find(std::uint64_t tick) const {
    for (auto it = entries_.rbegin(); it != entries_.rend(); ++it) {
      if (it->first == tick) return &it->second;
      if (it->first < tick) break;
    }
    return nullptr;
  }
  // Views only move forward: nothing older than `tick` is needed again.
  void forget_before(std::uint64_t tick) {
    while (!entries_.empty() && entries_.front().first < tick) entries_.pop_front();
  }
  void clear() { entries_.clear(); }
  std::size_t size() const { return entries_.size(); }

 private:
  std::size_t max_ticks_;
  std::deque<std::pair<std::uint64_t, Snapshot>> entries_;
};

// The states an agent acts on at tick k when its link is faulted (the agents'
// answers to sim_world's lockstep views, the in-process runner): those of the
// tick its view holds; null when it answers "not commanding" instead: nothing
// received yet, the held state older than the input timeout, or that tick no
// longer in `history`.
template <typename Snapshot>
const Snapshot* faulted_view_states(const StateView& view, std::uint64_t k, double period_s, double input_timeout_s,
                                    const StateHistory<Snapshot>& history) {
  const AgentInput input = classify_agent_input(view, k, period_s, input_timeout_s);
  if (input == AgentInput::kNone || input == AgentInput::kTimedOut) return nullptr;
  return history.find(view.tick);
}

}  // namespace swarm
