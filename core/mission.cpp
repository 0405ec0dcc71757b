#include "core/mission.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "core/formation_shapes.hpp"

namespace swarm {

std::vector<std::string> validate_obstacles_clear_of(const std::vector<Obstacle>& obstacles,
                                                     const std::vector<std::pair<VehicleId, Vec2>>& vehicles) {
  std::vector<std::string> problems;
  for (const auto& o : obstacles)
    for (const auto& [id, position] : vehicles)
      if (obstacle_clearance(position, o) < 0) {
        std::ostringstream m;
        m << "obstacle " << o.id << " (centre (" << o.center.x() << ", " << o.center.y() << "), radius " << o.radius
          << " m) covers vehicle " << id << " at (" << position.x() << ", " << position.y() << ")";
        problems.push_back(m.str());
      }
  return problems;
}

std::string describe_planar_limits(const WorldLimits& limits) {
  std::ostringstream s;
  s << "x [" << limits.x_min << ", " << limits.x_max << "], y [" << limits.y_min << ", " << limits.y_max << "] m";
  return s.str();
}

std::vector<std::string> validate_goal(const Vec2& goal, const WorldLimits& limits, const std::vector<Obstacle>& obstacles) {
  std::vector<std::string> problems;
  if (!goal.allFinite()) {
    problems.push_back("goal is not a finite position");
    return problems;
  }
  if (!limits.contains(goal.x(), goal.y())) {
    std::ostringstream s;
    s << "goal (" << goal.x() << ", " << goal.y() << ") is outside the world limits " << describe_planar_limits(limits);
    problems.push_back(s.str());
  }
  for (const auto& o : obstacles)
    if (obstacle_clearance(goal, o) < 0)
      problems.push_back("goal (" + std::to_string(goal.x()) + ", " + std::to_string(goal.y()) + ") is inside obstacle " + std::to_string(o.id));
  return problems;
}

std::vector<std::string> validate_obstacles(const std::vector<Obstacle>& obstacles, const WorldLimits& limits) {
  std::vector<std::string> problems;
  std::set<unsigned> ids;
  for (const auto& o : obstacles) {
    const std::string name = "obstacle " + std::to_string(o.id);
    if (o.id == 0) problems.push_back("obstacle id 0 is reserved (ids start at 1)");
    if (!ids.insert(o.id).second) problems.push_back(name + " is given twice");
    if (!o.center.allFinite() || !std::isfinite(o.radius)) {
      problems.push_back(name + " has a non-finite position or radius");
      continue;
    }
    if (!(o.radius > 0)) problems.push_back(name + " radius must be > 0");
    if (!limits.contains(o.center.x(), o.center.y())) {
      std::ostringstream m;
      m << name << " centre (" << o.center.x() << ", " << o.center.y() << ") is outside the world limits "
        << describe_planar_limits(limits);
      problems.push_back(m.str());
    }
  }
  return problems;
}

MissionItems newer_items(const MissionRevisions& held, const MissionRevisions& seen) {
  return {seen.formation > held.formation, seen.goal > held.goal, seen.obstacles > held.obstacles};
}

MissionItems adopt_newer(Mission& mission, const Mission& received) {
  const MissionItems newer = newer_items(mission.revisions, received.revisions);
  if (newer.formation) {
    mission.formation = received.formation;
    mission.revisions.formation = received.revisions.formation;
  }
  if (newer.goal) {
    mission.goal = received.goal;
    mission.revisions.goal = received.revisions.goal;
  }
  if (newer.obstacles) {
    mission.obstacles = received.obstacles;
    mission.revisions.obstacles = received.revisions.obstacles;
  }
  return newer;
}

MissionRevisions superseding(const MissionRevisions& running) {
  return {running.formation + 1, running.goal + 1, running.obstacles + 1};
}

std::vector<std::string> apply_event(Mission& m, const TimelineEvent& e, const WorldLimits& limits,
                                     const std::vector<VehicleId>& vehicles,
                                     const std::vector<std::pair<VehicleId, Vec2>>& positions) {
  using Kind = TimelineEvent::Kind;
  auto find = [&m](unsigned id) {
    return std::find_if(m.obstacles.begin(), m.obstacles.end(), [id](const Obstacle& o) { return o.id == id; });
  };
  switch (e.kind) {
    case Kind::kGoal: {
      auto problems = validate_goal(e.goal, limits, m.obstacles);
      if (!problems.empty()) return problems;
      m.goal = e.goal;
      ++m.revisions.goal;
      return {};
    }
    case Kind::kClearGoal:
      m.goal.reset();
      ++m.revisions.goal;
      return {};
    case Kind::kObstacleAdd:
    case Kind::kObstacleMove: {
      std::vector<Obstacle> next = m.obstacles;
      auto it = std::find_if(next.begin(), next.end(), [&e](const Obstacle& o) { return o.id == e.obstacle.id; });
      if (e.kind == Kind::kObstacleAdd && it != next.end())
        return {"obstacle " + std::to_string(e.obstacle.id) + " exists already (use move)"};
      if (e.kind == Kind::kObstacleMove && it == next.end())
        return {"obstacle " + std::to_string(e.obstacle.id) + " does not exist (use add)"};
      if (it == next.end()) next.push_back(e.obstacle); else *it = e.obstacle;
      auto problems = validate_obstacles(next, limits);
      for (auto& p : validate_obstacles_clear_of({e.obstacle}, positions)) problems.push_back(p);
      if (m.goal) {
        auto goal_problems = validate_goal(*m.goal, limits, next);
        for (auto& p : goal_problems) problems.push_back("obstacle " + std::to_string(e.obstacle.id) + " would cover the goal: " + p);
      }
      if (!problems.empty()) return problems;
      m.obstacles = next;
      ++m.revisions.obstacles;
      return {};
    }
    case Kind::kObstacleRemove: {
      auto it = find(e.obstacle.id);
      if (it == m.obstacles.end()) return {"obstacle " + std::to_string(e.obstacle.id) + " does not exist"};
      m.obstacles.erase(it);
      ++m.revisions.obstacles;
      return {};
    }
    case Kind::kFormation: {
      if (!e.formation) return {"formation change carries no formation"};
      auto problems = validate_formation(*e.formation, vehicles);
      if (!problems.empty()) return problems;
      // A shape's points go to the vehicles nearest them now.
      m.formation = assign_to_positions(*e.formation, positions);
      ++m.revisions.formation;
      return {};
    }
    case Kind::kLeader: {
      Formation next = m.formation;
      next.leader = e.leader;
      auto problems = validate_formation(next, vehicles);
      if (!problems.empty()) return problems;
      m.formation = next;
      ++m.revisions.formation;
      return {};
    }
  }
  return {"unknown event"};
}

std::string describe(const TimelineEvent& e) {
  using Kind = TimelineEvent::Kind;
  std::ostringstream s;
  switch (e.kind) {
    case Kind::kGoal: s << "goal -> (" << e.goal.x() << ", " << e.goal.y() << ")"; break;
    case Kind::kClearGoal: s << "goal cleared"; break;
    case Kind::kObstacleAdd: s << "obstacle " << e.obstacle.id << " added at (" << e.obstacle.center.x() << ", " << e.obstacle.center.y() << ") r " << e.obstacle.radius; break;
    case Kind::kObstacleMove: s << "obstacle " << e.obstacle.id << " moved to (" << e.obstacle.center.x() << ", " << e.obstacle.center.y() << ") r " << e.obstacle.radius; break;
    case Kind::kObstacleRemove: s << "obstacle " << e.obstacle.id << " removed"; break;
    case Kind::kFormation: s << "formation -> " << (e.formation ? e.formation->name : "?"); break;
    case Kind::kLeader: s << "leader -> " << e.leader; break;
  }
  return s.str();
}

}  // namespace swarm
