#pragma once
// The mission the swarm flies: formation, goal and obstacles, each with a
// revision so that the newest wins wherever it arrives from, the changes
// that can be made to it and their checks. Pure; knows nothing of scenario
// files (core/scenario.hpp builds the first mission from one).
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/formation.hpp"
#include "core/world.hpp"

namespace swarm {

// What a running swarm says of its world (swarm/world_info, published by
// sim_world): what tools without the scenario file validate a mission change
// against and show.
struct WorldView {
  std::string scenario;
  std::vector<VehicleId> vehicles;
  WorldLimits limits;
  bool lockstep = false;
};

// A mission change: at a simulated time in a scenario's timeline, or injected
// by the ground station (time unused).
struct TimelineEvent {
  enum class Kind { kGoal, kClearGoal, kObstacleAdd, kObstacleMove, kObstacleRemove, kFormation, kLeader };
  double time = 0;   // sim s
  Kind kind = Kind::kGoal;
  Vec2 goal = Vec2::Zero();
  Obstacle obstacle;            // add/move: full obstacle; remove: id only
  std::optional<Formation> formation;  // kFormation
  VehicleId leader = 0;         // kLeader
};

// The planar limits every position is checked against, as messages quote
// them: "x [-5, 5], y [-5, 5] m".
std::string describe_planar_limits(const WorldLimits& limits);

// Problems with a goal or obstacle set against the world and each other; empty
// when valid. Shared by the loader, the ground station and the agents.
std::vector<std::string> validate_goal(const Vec2& goal, const WorldLimits& limits,
                                       const std::vector<Obstacle>& obstacles);
std::vector<std::string> validate_obstacles(const std::vector<Obstacle>& obstacles, const WorldLimits& limits);
// Obstacles that cover a vehicle's planar position (a start inside an
// obstacle, or an obstacle injected on top of a flying vehicle); empty when clear.
std::vector<std::string> validate_obstacles_clear_of(const std::vector<Obstacle>& obstacles,
                                                     const std::vector<std::pair<VehicleId, Vec2>>& vehicles);

// The revision of each mission item: +1 per change of that item, so the
// newest wins wherever it arrives from (the DDS topics carry it; a lockstep
// state names the revisions its tick was computed with).
struct MissionRevisions {
  std::uint64_t formation = 0;  // 0: not received yet
  std::uint64_t goal = 0;
  std::uint64_t obstacles = 0;
  bool complete() const { return formation > 0 && goal > 0 && obstacles > 0; }
  bool covers(const MissionRevisions& other) const {
    return formation >= other.formation && goal >= other.goal && obstacles >= other.obstacles;
  }
  bool operator==(const MissionRevisions& o) const {
    return formation == o.formation && goal == o.goal && obstacles == o.obstacles;
  }
  bool operator!=(const MissionRevisions& o) const { return !(*this == o); }
};

struct Mission {
  Formation formation;
  std::optional<Vec2> goal;
  std::vector<Obstacle> obstacles;
  MissionRevisions revisions{1, 1, 1};  // a scenario's mission is revision 1 of each
};

// Which items of a mission (a change, a difference between revisions).
struct MissionItems {
  bool formation = false;
  bool goal = false;
  bool obstacles = false;
  bool any() const { return formation || goal || obstacles; }
};
// The items whose revision in `seen` is newer than in `held`.
MissionItems newer_items(const MissionRevisions& held, const MissionRevisions& seen);
// Takes each item of `received` whose revision is newer than `mission`'s
// (with that revision): the newest wins wherever it arrives from. Returns
// the items taken.
MissionItems adopt_newer(Mission& mission, const Mission& received);
// The revisions that supersede `running` item by item: what a mission
// published over a running one carries.
MissionRevisions superseding(const MissionRevisions& running);

// Applies a timeline event (or an injected change of the same kind) to the
// mission, bumping the changed item's revision. Returns the problems that make
// it invalid (and leaves the mission unchanged) or an empty list.
// `positions` (planar, m), when given, are where the vehicles are now: an
// obstacle added or moved on top of one is refused, and a formation made from
// a named shape has its points dealt to the vehicles nearest them
// (assign_to_positions).
std::vector<std::string> apply_event(Mission& mission, const TimelineEvent& event, const WorldLimits& limits,
                                     const std::vector<VehicleId>& vehicles,
                                     const std::vector<std::pair<VehicleId, Vec2>>& positions = {});

std::string describe(const TimelineEvent& event);

}  // namespace swarm
