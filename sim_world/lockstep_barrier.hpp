#pragma once
// sim_world's lockstep barrier: tick k may advance once every live agent has
// answered k and no live recorder lags more than the recorder window behind
// it (idl/swarm.idl, kTopicRecorderAck). Whoever keeps a tick waiting for
// longer than the answer timeout is declared lost and no longer waited for:
// an agent until it answers a state published since, a recorder until it is
// within the window again. DDS-free: the node says which vehicles have an
// alive command writer, which recorders matched or acknowledged, and when a
// tick timed out; RecorderKey names a recorder (the node's DDS writer handle).
//
// Answers arrive on DDS listener threads: each counts the tick's outstanding
// answers down once (count_agent_answer), so only the last one wakes the tick
// thread. The count is a hint: answered() recounts from the inbox before a
// tick advances. Not thread-safe: the node's mutex guards it.
#include <cstdint>
#include <map>
#include <vector>

#include "sim_world/command_inbox.hpp"

namespace swarm {

template <typename RecorderKey>
class LockstepBarrier {
 public:
  LockstepBarrier(const std::vector<VehicleId>& vehicles, std::uint64_t recorder_window_ticks)
      : window_ticks_(recorder_window_ticks) {
    for (const VehicleId id : vehicles) agents_[id] = AgentSlot{};
  }

  // ---- agents
  // Which vehicles have an alive command writer: clear, then mark each.
  void clear_live_writers() {
    for (auto& [id, a] : agents_) a.live_writer = false;
  }
  void mark_live_writer(VehicleId id) {
    if (const auto it = agents_.find(id); it != agents_.end()) it->second.live_writer = true;
  }
  // The vehicles with no alive command writer (as last marked), by id.
  std::vector<VehicleId> without_writer() const {
    std::vector<VehicleId> ids;
    for (const auto& [id, a] : agents_)
      if (!a.live_writer) ids.push_back(id);
    return ids;
  }
  // An admitted command of vehicle `id` answering `state_tick`: true if that
  // agent was lost and is back (it answered a state published since it was
  // lost; not "the current tick": with every agent lost nothing is waited
  // for, the ticks race ahead and no answer could ever be that fresh).
  bool rejoins(VehicleId id, std::uint64_t state_tick) {
    AgentSlot& a = agents_.at(id);
    if (!a.lost || state_tick <= a.lost_tick) return false;
    a.lost = false;
    return true;
  }
  // An agent's answer to `answered_tick` while `tick` is current: counted
  // down once per agent and tick. True when it was the last outstanding one.
  bool count_agent_answer(VehicleId id, std::uint64_t answered_tick, std::uint64_t tick) {
    return count_answer(agents_.at(id).counted_tick, answered_tick, tick);
  }

  // ---- recorders
  // A recorder matched or regained liveliness at `tick` (or acknowledged
  // before its match was seen): waited for from `tick` on. True if new.
  bool recorder_joined(const RecorderKey& key, std::uint64_t tick) { return recorders_.try_emplace(key, joining(tick)).second; }
  // A recorder left or lost liveliness: no longer holds the run. True if it was known.
  bool recorder_left(const RecorderKey& key) { return recorders_.erase(key) > 0; }
  struct AckOutcome {
    bool rejoined = false;   // it had been declared lost and is within the window again
    bool unblocked = false;  // it was behind the window at `tick` and no longer is (the tick may advance)
  };
  AckOutcome recorder_acked(const RecorderKey& key, std::uint64_t acked_tick, std::uint64_t tick) {
    RecorderSlot& r = recorders_.try_emplace(key, joining(tick)).first->second;
    const bool was_behind = behind(r, tick);
    if (!r.acked_any || acked_tick > r.tick) r.tick = acked_tick;
    r.acked_any = true;
    AckOutcome out;
    if (r.lost && !behind(r, tick)) {
      r.lost = false;
      out.rejoined = true;
    }
    out.unblocked = was_behind && !behind(r, tick);
    return out;
  }

  // ---- the tick
  // Counts what `tick` awaits (live agents not lost whose command does not
  // answer it, live recorders behind the window); true when nothing.
  bool answered(std::uint64_t tick, const CommandInbox& inbox) {
    int outstanding = 0;
    for (const auto& [id, a] : agents_)
      if (a.live_writer && !a.lost && !inbox.answers(id, tick)) ++outstanding;
    for (const auto& [key, r] : recorders_)
      if (!r.lost && behind(r, tick)) ++outstanding;
    outstanding_ = outstanding;
    return outstanding == 0;
  }
  int outstanding() const { return outstanding_; }
  // `tick` waited longer than the answer timeout: whoever it still awaits is lost.
  struct Lost {
    int recorders = 0;
    std::vector<VehicleId> agents;
  };
  Lost declare_lost(std::uint64_t tick, const CommandInbox& inbox) {
    Lost lost;
    for (auto& [key, r] : recorders_) {
      if (r.lost || !behind(r, tick)) continue;
      r.lost = true;
      ++lost.recorders;
      ++recorder_timeouts_;
    }
    for (auto& [id, a] : agents_) {
      if (a.lost || inbox.answers(id, tick) || !a.live_writer) continue;
      a.lost = true;
      a.lost_tick = tick;
      lost.agents.push_back(id);
    }
    return lost;
  }

  std::uint64_t wakeups_avoided() const { return wakeups_avoided_; }
  std::uint64_t recorder_timeouts() const { return recorder_timeouts_; }

 private:
  struct AgentSlot {
    bool live_writer = false;       // an alive command writer in this vehicle's partition (as last marked)
    bool lost = false;              // declared lost after the answer timeout
    std::uint64_t lost_tick = 0;    // the tick it was declared lost at
    std::uint64_t counted_tick = 0;  // tick + 1 whose answer was counted down (0: none)
  };
  struct RecorderSlot {
    bool acked_any = false;
    std::uint64_t tick = 0;          // the newest tick it acknowledged
    bool lost = false;               // declared lost, until it is within the window again
    std::uint64_t joined_tick = 0;   // the window counts from here until its first ack
  };
  static RecorderSlot joining(std::uint64_t tick) { return RecorderSlot{false, 0, false, tick}; }
  // A recorder holds the run back only once it lags more than the window: it
  // acknowledges the last tick of every batch, and reliability brings it every batch.
  bool behind(const RecorderSlot& r, std::uint64_t tick) const {
    return (r.acked_any ? r.tick : r.joined_tick) + window_ticks_ < tick;
  }
  bool count_answer(std::uint64_t& counted_tick, std::uint64_t answered_tick, std::uint64_t tick) {
    if (answered_tick != tick || counted_tick == tick + 1) return false;  // not this tick, or already counted
    counted_tick = tick + 1;  // + 1: 0 means "never counted"
    ++wakeups_avoided_;
    if (outstanding_ > 0 && --outstanding_ > 0) return false;
    --wakeups_avoided_;  // this one wakes the tick thread
    return true;
  }

  std::uint64_t window_ticks_;
  std::map<VehicleId, AgentSlot> agents_;
  std::map<RecorderKey, RecorderSlot> recorders_;
  int outstanding_ = 0;  // answers the current tick still awaits (as last counted)
  std::uint64_t wakeups_avoided_ = 0;
  std::uint64_t recorder_timeouts_ = 0;
};

}  // namespace swarm
