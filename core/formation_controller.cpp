#include "core/formation_controller.hpp"

#include <algorithm>

namespace swarm {

ForceBreakdown total_force(const Vec2& self, const std::vector<Neighbour>& neighbours, const LocalFormation& local,
                           const std::optional<Vec2>& goal, const std::vector<Obstacle>& obstacles,
                           const ObstacleGains& obstacle_gains) {
  ForceBreakdown out;
  // Positions of the cooperative vehicles by id, for the bending term (a
  // triple's ends need not be formation neighbours, core/formation_bending.hpp).
  std::vector<std::pair<VehicleId, const Vec2*>> at;
  if (!local.bending.empty() && !local.is_leader) {
    at.reserve(neighbours.size() + 1);
    at.emplace_back(local.self, &self);
    for (const Neighbour& n : neighbours)
      if (n.cooperative && n.id != local.self) at.emplace_back(n.id, &n.position);
    std::sort(at.begin(), at.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  }
  for (const Neighbour& n : neighbours) {
    if (n.id == local.self) continue;
    const auto edge = std::lower_bound(local.constrained.begin(), local.constrained.end(), n.id,
                                       [](const ConstrainedNeighbour& e, VehicleId id) { return e.id < id; });
    const bool constrained = edge != local.constrained.end() && edge->id == n.id;
    if (constrained && n.cooperative) {
      out.formation += pair_force(self, n.position, edge->distance, {edge->k, local.gains.b});  // eq. (19)
      out.errors.push_back({n.id, edge->distance - (n.position - self).norm()});             // eq. (16)
    } else {
      out.avoidance += avoidance_force(self, n.position, local.collision_avoidance_distance, local.gains);
    }
  }
  auto where = [&at](VehicleId id) -> const Vec2* {
    const auto it = std::lower_bound(at.begin(), at.end(), id, [](const auto& e, VehicleId v) { return e.first < v; });
    return it != at.end() && it->first == id ? it->second : nullptr;
  };
  // `at` is empty for the leader: it takes no share (core/formation_bending.hpp).
  if (!at.empty())
    for (const BendingTriple& t : local.bending) {
      const Vec2 *m = where(t.m), *j = where(t.j), *k = where(t.k);
      if (m && j && k)
        out.bending += bending_force(local.self, t, *m, *j, *k, local.bending_saturation, local.bending_trust);
    }
  if (goal && local.goal_distance) out.goal = goal_force(self, *goal, *local.goal_distance, local.gains);  // (20)-(22)
  for (const Obstacle& o : obstacles) out.obstacle += obstacle_force(self, o, obstacle_gains);  // (25)
  out.total = out.formation + out.avoidance + out.bending + out.goal + out.obstacle;  // (26) and bending
  return out;
}

QuadInput position_control(const QuadState& s, const Vec2& force, const ControllerConfig& c) {
  const double g = c.vehicle.gravity;
  QuadInput in;
  in.thrust = altitude_thrust(c.altitude_setpoint, s.position.z(), s.velocity.z(), s.euler.y(), s.euler.x(),
                              c.vehicle.mass, g, c.altitude);                                    // (27)
  in.tau_psi = yaw_torque(s.euler.z(), s.euler_rates.z(), c.yaw);                              // (28)
  in.tau_theta = pitch_torque(force.x(), s.velocity.x(), s.euler.y(), s.euler_rates.y(), g, c.position);  // (49)
  in.tau_phi = roll_torque(force.y(), s.velocity.y(), s.euler.x(), s.euler_rates.x(), g, c.position);     // (57)
  return in;
}

QuadInput level_hover(const QuadState& s, double hold_altitude, const ControllerConfig& c) {
  QuadInput in;
  in.thrust = altitude_thrust(hold_altitude, s.position.z(), s.velocity.z(), s.euler.y(), s.euler.x(),
                              c.vehicle.mass, c.vehicle.gravity, c.altitude);
  // The yaw PD of eq. (28) reused for roll and pitch: drives both to level.
  in.tau_psi = yaw_torque(s.euler.z(), s.euler_rates.z(), c.yaw);
  in.tau_theta = yaw_torque(s.euler.y(), s.euler_rates.y(), c.yaw);
  in.tau_phi = yaw_torque(s.euler.x(), s.euler_rates.x(), c.yaw);
  return in;
}

QuadInput brake_to_hover(const QuadState& s, double hold_altitude, const ControllerConfig& c) {
  QuadInput in = level_hover(s, hold_altitude, c);  // thrust (27) at the hold altitude, yaw (28)
  NestedSaturationParams teel = c.position;
  teel.bounds_order = BoundsOrder::kB1Outermost;
  const double g = c.vehicle.gravity;
  in.tau_theta = pitch_torque(0.0, s.velocity.x(), s.euler.y(), s.euler_rates.y(), g, teel);  // (49), F = 0
  in.tau_phi = roll_torque(0.0, s.velocity.y(), s.euler.x(), s.euler_rates.x(), g, teel);     // (57), F = 0
  return in;
}

}  // namespace swarm
