#include "core/mission_keeper.hpp"

#include <cstdio>
#include <utility>

#include "core/constants.hpp"

namespace swarm {
namespace {

std::vector<std::pair<VehicleId, Vec2>> planar_positions(const WorldState& world) {
  std::vector<std::pair<VehicleId, Vec2>> planar;
  planar.reserve(world.vehicles.size());
  for (const auto& v : world.vehicles) planar.emplace_back(v.id, v.state.position.head<2>());
  return planar;
}

std::string fixed3(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f", v);
  return text;
}

}  // namespace

MissionKeeper::MissionKeeper(const Scenario& scenario)
    : mission_(mission_from_scenario(scenario)),
      timeline_(scenario.timeline),
      limits_(scenario.world.limits),
      vehicles_(scenario.vehicle_ids()),
      redeal_(scenario.redeal) {}

KeeperUpdate MissionKeeper::update(WorldState& world, const Mission* received) {
  KeeperUpdate out;
  if (received) out.adopted = adopt_newer(mission_, *received);
  out.changed = out.adopted.any();
  apply_timeline(world, out);
  if (out.changed) redeal_.restart(world.time);
  watch_redeal(world, out);
  if (out.changed) world.obstacles = mission_.obstacles;
  return out;
}

void MissionKeeper::apply_timeline(const WorldState& world, KeeperUpdate& out) {
  while (next_event_ < timeline_.size() && timeline_[next_event_].time <= world.time + kTimeEpsilon_s) {
    const TimelineEvent& event = timeline_[next_event_++];
    const auto problems = apply_event(mission_, event, limits_, vehicles_, planar_positions(world));
    if (problems.empty()) {
      out.notes.push_back({world.time, false, "timeline: " + describe(event)});
      out.changed = true;
    } else {
      out.notes.push_back({world.time, true, "timeline event rejected (" + describe(event) + "): " + problems.front()});
    }
  }
}

void MissionKeeper::watch_redeal(const WorldState& world, KeeperUpdate& out) {
  // Positions only on the ticks the watch looks at (once per simulated second).
  std::vector<std::pair<VehicleId, Vec2>> planar;
  if (redeal_.due(world.time)) planar = planar_positions(world);
  auto next = redeal_.update(world.time, mission_.formation, planar);
  if (!next) return;
  const bool densified = next->edges.size() != mission_.formation.edges.size();
  const double before = max_pair_error(mission_.formation, planar);
  mission_.formation = std::move(*next);
  ++mission_.revisions.formation;
  out.notes.push_back({world.time, false,
                       "formation stalled at max pair error " + fixed3(before) + " m: " +
                           (densified ? "every pair bound at the shape's distances"
                                      : "points dealt again from where the vehicles are") +
                           " (formation revision " + std::to_string(mission_.revisions.formation) + ", now " +
                           fixed3(max_pair_error(mission_.formation, planar)) + " m)"});
  out.changed = true;
}

WorldState initial_world(const Scenario& scenario, const Mission& mission) {
  std::vector<std::pair<VehicleId, QuadState>> initial;
  for (const auto& v : scenario.vehicles) initial.emplace_back(v.id, v.initial);
  WorldState world = make_world(initial, scenario.world);
  world.obstacles = mission.obstacles;
  return world;
}

}  // namespace swarm
