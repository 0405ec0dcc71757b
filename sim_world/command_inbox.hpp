#pragma once
// sim_world's command inbox: the newest command of every vehicle, admitted
// only from a writer on that vehicle's command topic or, for a batch, in that
// vehicle's partition (idl/swarm.idl), and only with finite inputs. The one
// place that says whether a vehicle's command answers a tick. DDS-free: the
// node converts each ControlCommand sample and says which vehicles its
// writer may command (its topic's, or its partitions').
#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include "core/formation.hpp"
#include "core/quadrotor_dynamics.hpp"

namespace swarm {

// The fields of a ControlCommand (idl/swarm.idl) the simulator uses.
struct ReceivedCommand {
  VehicleId vehicle = 0;
  std::uint64_t sequence = 0;        // the agent's per-vehicle counter
  std::uint64_t state_tick = 0;      // the tick of the state it answers
  std::int64_t state_wall_stamp_ns = 0;  // that state's wall stamp (0: none), for the latency
  bool not_commanding = false;       // the agent has no input to act on: hold nothing new
  QuadInput input;
};

// A command writer as far as discovery has told: the vehicles it may command.
struct CommandSender {
  bool batch = false;              // a CommandBatch writer (kTopicCommandBatch)
  bool resolved = false;           // its partitions are known (discovery data arrived)
  std::vector<VehicleId> vehicles;  // its topic's vehicle (a ControlCommand writer: exactly one) or its partitions'
  bool alive = true;
};

// The matched command writers, by WriterKey (the node's DDS writer handle),
// and the vehicles each may command. A sample may come before its writer's
// match callback, and a writer's partitions are known only once its discovery
// data is here: until then it commands no vehicle (its samples are dropped
// as unverified). Not thread-safe: the node's mutex guards it.
template <typename WriterKey>
class CommandSenders {
 public:
  // `vehicles_of(key)`: the vehicles its partitions name (std::nullopt while
  // its discovery data is not here), asked until it answers.
  template <typename VehiclesOf>
  const CommandSender& sender(const WriterKey& key, bool batch, VehiclesOf&& vehicles_of) {
    CommandSender& w = senders_[key];
    w.batch = w.batch || batch;
    if (!w.resolved) {
      if (std::optional<std::vector<VehicleId>> vehicles = vehicles_of(key)) {
        w.resolved = true;
        w.vehicles = std::move(*vehicles);
        // A single command's writer belongs to exactly one vehicle, or to
        // none; a batch's to each vehicle whose partition it announced.
        if (!w.batch && w.vehicles.size() != 1) w.vehicles.clear();
      }
    }
    return w;
  }
  // Matched / regained liveliness (alive), or unmatched / lost it.
  void set_alive(const WriterKey& key, bool alive, bool batch) {
    CommandSender& w = senders_[key];
    w.alive = alive;
    w.batch = w.batch || batch;
  }
  // Writers alive now: one per agent process (its command or batch writer).
  std::size_t alive() const {
    std::size_t n = 0;
    for (const auto& [key, w] : senders_) n += w.alive;
    return n;
  }
  // The vehicles of every alive writer (resolving those not resolved yet).
  template <typename VehiclesOf>
  std::vector<VehicleId> live_vehicles(VehiclesOf&& vehicles_of) {
    std::vector<VehicleId> live;
    for (auto& [key, w] : senders_) {
      if (!w.alive) continue;
      const CommandSender& resolved = sender(key, w.batch, vehicles_of);
      live.insert(live.end(), resolved.vehicles.begin(), resolved.vehicles.end());
    }
    return live;
  }

 private:
  std::map<WriterKey, CommandSender> senders_;
};

class CommandInbox {
 public:
  enum class Admission {
    kAccepted,    // the vehicle's newest command now
    kNotOurs,     // no such vehicle in this world
    kUnverified,  // the sender's partitions are not discovered yet: dropped like a lost sample
    kForeign,     // the sender is not in the vehicle's partition: refused
    kNonFinite,   // a NaN or infinite input: refused
    kOlder,       // answers an older tick than the command held: a late duplicate, ignored
  };

  explicit CommandInbox(const std::vector<VehicleId>& vehicles);

  // Takes `command` from `sender` if it is admitted; counts the refusals.
  Admission admit(const ReceivedCommand& command, const CommandSender& sender);

  // Whether the vehicle holds a command and it answers `tick`.
  bool answers(VehicleId id, std::uint64_t tick) const;
  // Lockstep: the vehicle's answer to `tick` if it has not been taken yet (taken now).
  std::optional<ReceivedCommand> take_answer(VehicleId id, std::uint64_t tick);
  // Realtime: the vehicle's newest command if it is new since the last one
  // taken and commands something (taken now).
  std::optional<ReceivedCommand> take_newest(VehicleId id);

  const std::vector<VehicleId>& vehicles() const { return vehicles_; }
  std::uint64_t received(VehicleId id) const { return slots_.at(id).received; }
  std::uint64_t refused_non_finite(VehicleId id) const { return slots_.at(id).refused; }
  std::uint64_t refused_foreign() const { return foreign_; }
  std::uint64_t dropped_unverified() const { return unverified_; }

 private:
  struct Slot {
    ReceivedCommand latest;
    bool has_command = false;
    std::uint64_t taken_sequence = 0;  // the sequence number last taken to the world
    bool taken_any = false;
    std::uint64_t received = 0;
    std::uint64_t refused = 0;  // non-finite
  };
  bool new_since_taken(const Slot& slot) const {
    return !(slot.taken_any && slot.taken_sequence == slot.latest.sequence);
  }

  std::vector<VehicleId> vehicles_;
  std::map<VehicleId, Slot> slots_;
  std::uint64_t foreign_ = 0;
  std::uint64_t unverified_ = 0;
};

}  // namespace swarm
