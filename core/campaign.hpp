#pragma once
// The safety campaign (docs/safety.md): random, seeded missions that a
// swarm user would fly, written as ordinary scenario YAML so that the same
// file runs in process and through the real processes (deploy/run_swarm.sh),
// and judged by what matters: collisions, obstacle entries, separation,
// whether and when the formation settled after the last mission change.
// Pure: no I/O, no clock; one seed gives one mission, always the same.
#include <cstdint>
#include <string>
#include <vector>

#include "core/scenario.hpp"

namespace swarm {

struct CampaignRanges {
  std::size_t min_vehicles = 3;
  std::size_t max_vehicles = 30;
  std::size_t max_obstacles = 4;
  std::size_t max_goal_changes = 2;
  enum class Density { kAny, kDense, kSparse } density = Density::kAny;  // kAny: a coin flip per mission
};

// What a mission is made of, for the tables (the YAML has the rest).
struct MissionSpec {
  std::uint64_t seed = 0;
  std::string shape;          // one of shape_names()
  bool dense = true;
  std::size_t vehicles = 0;
  double spacing = 2.0;       // m
  std::size_t obstacles = 0;
  std::size_t goal_changes = 0;
  bool formation_change = false;
  double last_change_s = 0;   // sim s of the last timeline event (0: none)
  double duration_s = 0;      // sim s the mission lasts
  std::string yaml;           // the scenario file
};

// The mission of `seed`. Every start is at least 1 m from every other and
// clear of every obstacle; obstacles lie across the path to the goal; goals
// are clear of obstacles. Valid for parse_scenario by construction (tested).
MissionSpec make_mission(std::uint64_t seed, const CampaignRanges& ranges = {});

// The same mission flown under another law (controller.law, core/control_law.hpp):
// "paper" leaves it as it is; "flocking" adds controller: {law: flocking} with
// the alpha-lattice's side d = the mission's spacing. Throws std::invalid_argument
// for another name.
MissionSpec with_law(MissionSpec mission, const std::string& law);

struct MissionOutcome {
  std::uint64_t seed = 0;
  std::size_t vehicle_collisions = 0;   // world events
  std::size_t obstacle_entries = 0;     // world events
  std::size_t out_of_bounds = 0;        // world events
  double min_separation = 0;            // m, 3-D, over the whole run
  double min_obstacle_clearance = 0;    // m, planar, over the whole run (inf: no obstacle)
  bool settled = false;                 // max pair and goal error within tolerance for the hold time at the end
  double settle_after_last_change_s = -1;  // sim s from the last change to the start of the final settled stretch
  double final_max_error = 0;           // m
  double final_goal_error = 0;          // m, leader to goal at the end (NaN: no goal)
  // Law-neutral measures (a flock has no leader and no shape to settle to):
  double final_centre_goal_error = 0;   // m, mean position of the vehicles to the goal at the end (NaN: no goal)
  // sim s from the last change until every vehicle's planar speed stayed below
  // kRestSpeed for the settle hold time, to the end (-1: not at rest at the end).
  double rest_after_last_change_s = -1;
  // Control effort: mean over vehicles of the integral of tau_theta^2 + tau_phi^2
  // over the whole run, (rad/s^2)^2 s (the commands the law sent).
  double control_effort = 0;
  double wall_s = 0;                    // filled by the runner
};

inline constexpr double kRestSpeed = 0.05;  // m/s

// Flies the mission in process (core/inprocess_run) and judges it.
MissionOutcome fly_mission(const MissionSpec& mission);

}  // namespace swarm
