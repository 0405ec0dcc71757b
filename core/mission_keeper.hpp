#pragma once
// The mission's keeper: the one place that holds the mission a world flies
// and changes it. sim_world keeps a DDS run's mission (and mirrors it on the
// mission topics, so late joiners get the newest revision from it); the
// in-process runner keeps its own the same way, so both runs fly the same
// revisions from the same ticks. Pure.
//
// Once per tick, before the agents look (update()):
//   1. adopt each item of a mission received from elsewhere (the ground
//      station's injections) whose revision is newer than the one held;
//   2. apply the scenario timeline's events due at the world's time;
//   3. if either changed the mission, measure the re-deal watch's progress
//      afresh from now; then let it re-deal a stalled shape
//      (core/formation_redeal.hpp) as a new formation revision;
//   4. if the mission changed, give the world its obstacles.
// It returns what happened; the caller logs it (or keeps it).
#include <string>
#include <vector>

#include "core/formation_redeal.hpp"
#include "core/mission.hpp"
#include "core/scenario.hpp"
#include "core/world.hpp"

namespace swarm {

// One line about a change the keeper made or refused, for its caller's log.
struct MissionNote {
  double time = 0;       // sim s of the tick
  bool refused = false;  // a timeline event refused (a warning); else a change made
  std::string text;      // e.g. "timeline: goal (3, 4)"; a refusal names the event and its first problem
};

struct KeeperUpdate {
  bool changed = false;            // the mission changed at this tick (mirror it); the world has its obstacles
  MissionItems adopted;            // the items taken from the received mission
  std::vector<MissionNote> notes;  // timeline events applied or refused, a re-deal: in the order they happened
};

class MissionKeeper {
 public:
  // The scenario's mission (revision 1 of each item) and its timeline.
  explicit MissionKeeper(const Scenario& scenario);
  const Mission& mission() const { return mission_; }
  // Whether `seen` names a newer revision of some item than the one held
  // (lets a caller skip copying a received mission out on every tick).
  bool is_news(const MissionRevisions& seen) const { return newer_items(mission_.revisions, seen).any(); }
  // One tick at `world.time`: steps 1-4 above. `received` (may be null): a
  // mission from elsewhere, its items adopted where their revision is newer.
  KeeperUpdate update(WorldState& world, const Mission* received = nullptr);
  const RedealWatch& redeal() const { return redeal_; }

 private:
  void apply_timeline(const WorldState& world, KeeperUpdate& out);
  void watch_redeal(const WorldState& world, KeeperUpdate& out);

  Mission mission_;
  std::vector<TimelineEvent> timeline_;  // sorted by time
  std::size_t next_event_ = 0;
  WorldLimits limits_;
  std::vector<VehicleId> vehicles_;
  RedealWatch redeal_;
};

// The scenario's world at tick 0 (vehicles at their initial poses, at rest)
// with `mission`'s obstacles.
WorldState initial_world(const Scenario& scenario, const Mission& mission);

}  // namespace swarm
