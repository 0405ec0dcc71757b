#include "dds/translators.hpp"

#include <cmath>
#include <sstream>

namespace swarm::dds {

msg::Vec3 to_msg(const Eigen::Vector3d& v) {
  msg::Vec3 m;
  m.x(v.x());
  m.y(v.y());
  m.z(v.z());
  return m;
}
Eigen::Vector3d from_msg(const msg::Vec3& v) { return {v.x(), v.y(), v.z()}; }
msg::Vec3 to_msg(const Vec2& v) { return to_msg(Eigen::Vector3d(v.x(), v.y(), 0.0)); }

msg::VehicleMode to_msg(VehicleMode mode) {
  switch (mode) {
    case VehicleMode::kWaiting: return msg::VEHICLE_WAITING;
    case VehicleMode::kActive: return msg::VEHICLE_ACTIVE;
    case VehicleMode::kFailsafe: return msg::VEHICLE_FAILSAFE;
  }
  return msg::VEHICLE_WAITING;
}
VehicleMode from_msg(msg::VehicleMode mode) {
  switch (mode) {
    case msg::VEHICLE_ACTIVE: return VehicleMode::kActive;
    case msg::VEHICLE_FAILSAFE: return VehicleMode::kFailsafe;
    default: return VehicleMode::kWaiting;
  }
}

msg::VehicleState to_msg(VehicleId id, const QuadState& s, VehicleMode mode) {
  msg::VehicleState m;
  m.vehicle_id(id);
  m.position(to_msg(s.position));
  m.velocity(to_msg(s.velocity));
  m.euler(to_msg(s.euler));
  m.euler_rates(to_msg(s.euler_rates));
  m.mode(to_msg(mode));
  return m;
}

VehicleSnapshot from_msg(const msg::VehicleState& m) {
  VehicleSnapshot v;
  v.id = m.vehicle_id();
  v.state.position = from_msg(m.position());
  v.state.velocity = from_msg(m.velocity());
  v.state.euler = from_msg(m.euler());
  v.state.euler_rates = from_msg(m.euler_rates());
  v.mode = from_msg(m.mode());
  return v;
}

std::vector<VehicleSnapshot> snapshots_from_msg(const msg::SwarmState& s) {
  std::vector<VehicleSnapshot> out;
  out.reserve(s.vehicles().size());
  for (const auto& v : s.vehicles()) out.push_back(from_msg(v));
  return out;
}

void to_msg(const VehicleView& view, msg::VehicleView& out) {
  out.own(to_msg(view.own.id, view.own.state, view.own.mode));
  auto& neighbours = out.neighbours();
  neighbours.resize(view.neighbours.size());
  for (std::size_t i = 0; i < view.neighbours.size(); ++i) {
    const NeighbourEntry& n = view.neighbours[i];
    neighbours[i].state(to_msg(n.vehicle.id, n.vehicle.state, n.vehicle.mode));
    neighbours[i].state_tick(n.state_tick);
  }
  out.neighbours_stale(view.neighbours_stale);
}

void from_msg(const msg::VehicleView& m, VehicleView& out) {
  out.self = m.own().vehicle_id();
  out.tick = m.tick();
  out.has_own = true;
  out.own = from_msg(m.own());
  out.neighbours.resize(m.neighbours().size());
  for (std::size_t i = 0; i < m.neighbours().size(); ++i) {
    out.neighbours[i].vehicle = from_msg(m.neighbours()[i].state());
    out.neighbours[i].state_tick = m.neighbours()[i].state_tick();
  }
  out.neighbours_stale = m.neighbours_stale();
}

void to_msg(const QuadInput& in, msg::ControlCommand& out) {
  out.thrust(in.thrust);
  out.tau_theta(in.tau_theta);
  out.tau_phi(in.tau_phi);
  out.tau_psi(in.tau_psi);
}

QuadInput from_msg(const msg::ControlCommand& c) { return {c.thrust(), c.tau_theta(), c.tau_phi(), c.tau_psi()}; }

msg::Formation to_msg(const Formation& f, std::uint64_t revision) {
  msg::Formation m;
  m.revision(revision);
  m.name(f.name.substr(0, msg::kFormationNameMax));
  m.member_ids(f.members);
  m.leader_id(f.leader);
  std::vector<msg::FormationEdge> edges;
  edges.reserve(f.edges.size());
  for (const auto& e : f.edges) {
    msg::FormationEdge me;
    me.id_i(e.id_i);
    me.id_j(e.id_j);
    me.distance(e.distance);
    edges.push_back(me);
  }
  m.edges(edges);
  m.gain_k(f.gains.k);
  m.gain_b(f.gains.b);
  m.collision_avoidance_distance(f.collision_avoidance_distance);
  return m;
}

Formation from_msg(const msg::Formation& m) {
  Formation f;
  f.name = m.name();
  f.members = m.member_ids();
  f.leader = m.leader_id();
  for (const auto& e : m.edges()) f.edges.push_back({e.id_i(), e.id_j(), e.distance()});
  f.gains = {m.gain_k(), m.gain_b()};
  f.collision_avoidance_distance = m.collision_avoidance_distance();
  return f;
}

msg::Goal to_msg(const std::optional<Vec2>& goal, std::uint64_t revision) {
  msg::Goal m;
  m.revision(revision);
  m.active(goal.has_value());
  m.x(goal ? goal->x() : 0.0);
  m.y(goal ? goal->y() : 0.0);
  return m;
}

std::optional<Vec2> from_msg(const msg::Goal& m) {
  if (!m.active()) return std::nullopt;
  return Vec2(m.x(), m.y());
}

msg::ObstacleSet to_msg(const std::vector<Obstacle>& obstacles, std::uint64_t revision, msg::ObstacleAction action,
                        std::uint32_t last_id) {
  msg::ObstacleSet m;
  m.revision(revision);
  m.last_action(action);
  m.last_obstacle_id(last_id);
  std::vector<msg::Obstacle> list;
  for (const auto& o : obstacles) {
    msg::Obstacle mo;
    mo.obstacle_id(o.id);
    mo.x(o.center.x());
    mo.y(o.center.y());
    mo.radius(o.radius);
    list.push_back(mo);
  }
  m.obstacles(list);
  return m;
}

std::vector<Obstacle> from_msg(const msg::ObstacleSet& m) {
  std::vector<Obstacle> out;
  for (const auto& o : m.obstacles()) out.push_back({o.obstacle_id(), Vec2(o.x(), o.y()), o.radius()});
  return out;
}

msg::WorldEvent to_msg(const WorldEvent& e) {
  msg::WorldEvent m;
  switch (e.kind) {
    case WorldEventKind::kCollisionVehicles: m.kind(msg::EVENT_COLLISION_VEHICLES); break;
    case WorldEventKind::kCollisionObstacle: m.kind(msg::EVENT_COLLISION_OBSTACLE); break;
    case WorldEventKind::kFailsafeEnter: m.kind(msg::EVENT_FAILSAFE_ENTER); break;
    case WorldEventKind::kFailsafeExit: m.kind(msg::EVENT_FAILSAFE_EXIT); break;
    case WorldEventKind::kOutOfBounds: m.kind(msg::EVENT_OUT_OF_BOUNDS); break;
    case WorldEventKind::kGroundImpact: m.kind(msg::EVENT_GROUND_IMPACT); break;
  }
  m.sim_time(e.time);
  m.vehicle_id(e.vehicle);
  m.other_id(e.other);
  m.distance(e.distance);
  return m;
}

std::optional<WorldEventKind> from_msg(msg::WorldEventKind k) {
  switch (k) {
    case msg::EVENT_COLLISION_VEHICLES: return WorldEventKind::kCollisionVehicles;
    case msg::EVENT_COLLISION_OBSTACLE: return WorldEventKind::kCollisionObstacle;
    case msg::EVENT_FAILSAFE_ENTER: return WorldEventKind::kFailsafeEnter;
    case msg::EVENT_FAILSAFE_EXIT: return WorldEventKind::kFailsafeExit;
    case msg::EVENT_OUT_OF_BOUNDS: return WorldEventKind::kOutOfBounds;
    case msg::EVENT_GROUND_IMPACT: return WorldEventKind::kGroundImpact;
    case msg::EVENT_AGENT_LOST:
    case msg::EVENT_AGENT_JOINED: return std::nullopt;
  }
  return std::nullopt;
}

const char* world_event_kind(msg::WorldEventKind k) {
  switch (k) {
    case msg::EVENT_COLLISION_VEHICLES: return "collision_vehicles";
    case msg::EVENT_COLLISION_OBSTACLE: return "collision_obstacle";
    case msg::EVENT_FAILSAFE_ENTER: return "failsafe_enter";
    case msg::EVENT_FAILSAFE_EXIT: return "failsafe_exit";
    case msg::EVENT_AGENT_LOST: return "agent_lost";
    case msg::EVENT_AGENT_JOINED: return "agent_joined";
    case msg::EVENT_OUT_OF_BOUNDS: return "out_of_bounds";
    case msg::EVENT_GROUND_IMPACT: return "ground_impact";
  }
  return "unknown";
}

std::string describe(const msg::WorldEvent& e) {
  std::ostringstream s;
  switch (e.kind()) {
    case msg::EVENT_COLLISION_VEHICLES: s << "COLLISION vehicles " << e.vehicle_id() << " and " << e.other_id() << " at " << e.distance() << " m"; break;
    case msg::EVENT_COLLISION_OBSTACLE: s << "COLLISION vehicle " << e.vehicle_id() << " inside obstacle " << e.other_id(); break;
    case msg::EVENT_FAILSAFE_ENTER: s << "vehicle " << e.vehicle_id() << " entered failsafe (commands timed out)"; break;
    case msg::EVENT_FAILSAFE_EXIT: s << "vehicle " << e.vehicle_id() << " left failsafe (commands returned)"; break;
    case msg::EVENT_AGENT_LOST: s << "agent " << e.vehicle_id() << " lost"; break;
    case msg::EVENT_AGENT_JOINED: s << "agent " << e.vehicle_id() << " joined"; break;
    case msg::EVENT_OUT_OF_BOUNDS: s << "vehicle " << e.vehicle_id() << " left the world limits (" << e.distance() << " m outside)"; break;
    case msg::EVENT_GROUND_IMPACT: s << "vehicle " << e.vehicle_id() << " hit the ground at " << e.distance() << " m/s"; break;
  }
  return s.str();
}

std::vector<std::string> check_sample(const msg::Goal& g, const WorldLimits& limits,
                                      const std::vector<Obstacle>& obstacles) {
  if (!g.active()) return {};
  return validate_goal(Vec2(g.x(), g.y()), limits, obstacles);
}

std::vector<std::string> check_sample(const msg::ObstacleSet& set, const WorldLimits& limits) {
  return validate_obstacles(from_msg(set), limits);
}

std::vector<std::string> check_sample(const msg::Formation& f, const std::vector<VehicleId>& vehicles) {
  return validate_formation(from_msg(f), vehicles);
}

}  // namespace swarm::dds
