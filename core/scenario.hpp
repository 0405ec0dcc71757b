#pragma once
// A scenario file (YAML): vehicles, world, mission, controller parameters,
// faults and a timeline of mission changes. Loaded once, validated field by
// field; any problem throws ScenarioError whose message names the field.
// Every key, unit, default and range: docs/scenarios.md.
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/constants.hpp"
#include "core/formation.hpp"
#include "core/formation_controller.hpp"
#include "core/formation_redeal.hpp"
#include "core/mission.hpp"
#include "core/world.hpp"

namespace swarm {

class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct VehicleSpec {
  VehicleId id = 0;
  QuadState initial;  // position and yaw from the file, at rest
};

struct AgentConfig {
  double rate_hz = 100.0;            // control cycles per second (realtime)
  double input_timeout_s = 0.5;      // older swarm state: hold a level hover
};

struct RunConfig {
  double duration_s = 120.0;          // sim s a run lasts unless settled earlier
  double settle_tolerance = 0.05;     // m, max pair error and goal error to call it settled
  double settle_hold_s = 3.0;         // sim s the tolerance must hold
};

struct Scenario {
  std::string name;
  std::string description;
  std::string source;           // file path or "<string>"
  WorldConfig world;
  std::vector<VehicleSpec> vehicles;  // sorted by id
  Formation formation;
  std::optional<Vec2> goal;
  std::vector<Obstacle> obstacles;
  ControllerConfig controller;
  AgentConfig agent;
  RunConfig run;
  std::vector<TimelineEvent> timeline;  // sorted by time
  // The mission keeper's re-deal of a stalled shape (core/formation_redeal.hpp).
  RedealParams redeal;
  std::vector<VehicleId> vehicle_ids() const;
  // "vehicle 9 is not in scenario 'x' (its vehicles: 1, 2, 3)" for the first
  // of `ids` the scenario does not have; empty when it has them all.
  std::string unknown_vehicle(const std::vector<VehicleId>& ids) const;
  // True once sim time t reached the timeline's last event (or there is
  // none): a formation settled before a scheduled mission change has not
  // flown the scenario yet, so "until settled" waits for this too.
  bool timeline_done_at(double t) const { return timeline.empty() || t + kTimeEpsilon_s >= timeline.back().time; }
};

Scenario load_scenario(const std::string& path);
Scenario parse_scenario(const std::string& yaml_text, const std::string& source = "<string>");

// A formation given as a YAML mapping (the scenario's `formation:` section,
// e.g. "{shape: line, spacing: 2}"), applied on top of `previous` (members,
// leader and gains carry over unless given). Throws ScenarioError.
Formation parse_formation_change(const std::string& yaml_mapping, const std::vector<VehicleId>& vehicles,
                                 const Formation& previous);

// Every key a scenario file may hold, as dotted paths from the top ("world",
// "world.limits.x", "vehicles[].yaw"; "[]" marks a list's entries). The
// parser refuses any other key; docs/scenarios.md documents each one.
std::vector<std::string> scenario_keys();

// A screen of text on what a valid scenario flies (vehicles, world,
// formation, goal, obstacles, controller options, disturbances, timeline,
// duration): what `sim_world --check FILE` prints.
std::string scenario_summary(const Scenario& scenario);

// The same change given key by key (the ground station's injection commands):
// each set value is the mapping's key of that name, with the same checks and
// messages. Throws ScenarioError.
struct FormationChange {
  std::optional<std::string> shape;
  std::optional<double> spacing;                            // m
  std::optional<std::string> density;                       // auto, dense or sparse
  std::optional<std::vector<std::vector<double>>> distances;  // m, over the members
  std::optional<std::vector<VehicleId>> members;
  std::optional<VehicleId> leader;
  std::optional<std::string> name;
};
Formation apply_formation_change(const FormationChange& change, const std::vector<VehicleId>& vehicles,
                                 const Formation& previous);

// The scenario's mission at t = 0 (revision 1 of each item).
Mission mission_from_scenario(const Scenario& scenario);

}  // namespace swarm
