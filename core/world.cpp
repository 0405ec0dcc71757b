#include "core/world.hpp"

#include <algorithm>
#include <cmath>

#include "core/constants.hpp"
#include "core/spatial_grid.hpp"

namespace swarm {

int WorldConfig::physics_steps_per_tick() const {
  return std::max(1, static_cast<int>(std::lround(physics_rate_hz / state_rate_hz)));
}

WorldState make_world(const std::vector<std::pair<VehicleId, QuadState>>& initial, const WorldConfig& config) {
  WorldState w;
  w.rng.seed(config.disturbances.seed);
  for (const auto& [id, state] : initial) {
    SimVehicle v;
    v.id = id;
    v.state = state;
    v.hold_altitude = state.position.z();
    w.vehicles.push_back(v);
  }
  std::sort(w.vehicles.begin(), w.vehicles.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
  return w;
}

SimVehicle* find_vehicle(WorldState& w, VehicleId id) {
  auto it = std::lower_bound(w.vehicles.begin(), w.vehicles.end(), id,
                             [](const SimVehicle& v, VehicleId x) { return v.id < x; });
  return (it != w.vehicles.end() && it->id == id) ? &*it : nullptr;
}

void apply_command(WorldState& w, VehicleId id, const QuadInput& command) {
  if (SimVehicle* v = find_vehicle(w, id)) {
    v->command = command;
    v->last_command_time = w.time;
  }
}

namespace {

QuadInput effective_input(const SimVehicle& v, const WorldConfig& c) {
  switch (v.mode) {
    case VehicleMode::kActive: return v.command;
    // Lost agent: brake to a hover (a level attitude alone would keep the drift).
    case VehicleMode::kFailsafe: return brake_to_hover(v.state, v.hold_altitude, c.failsafe);
    case VehicleMode::kWaiting:
      if (v.state.position.z() <= 0.0) return QuadInput{};  // motors idle on the ground
      return level_hover(v.state, v.hold_altitude, c.failsafe);
  }
  return QuadInput{};
}

void update_modes(WorldState& w, const WorldConfig& c, std::vector<WorldEvent>& events) {
  for (SimVehicle& v : w.vehicles) {
    const bool has_command = v.last_command_time >= 0.0;
    // Small slack so "timeout = 0.5 s" at 100 Hz does not flip on rounding.
    const bool fresh = has_command && (w.time - v.last_command_time) <= c.command_timeout_s + kTimeEpsilon_s;
    if (v.mode != VehicleMode::kFailsafe && has_command && !fresh) {
      v.mode = VehicleMode::kFailsafe;
      v.hold_altitude = v.state.position.z();
      events.push_back({WorldEventKind::kFailsafeEnter, w.time, v.id, 0, 0.0});
    } else if (v.mode == VehicleMode::kFailsafe && fresh) {
      v.mode = VehicleMode::kActive;
      events.push_back({WorldEventKind::kFailsafeExit, w.time, v.id, 0, 0.0});
    } else if (v.mode == VehicleMode::kWaiting && fresh) {
      v.mode = VehicleMode::kActive;
    }
  }
}

// Vehicle pairs closer than the collision distance (3-D), found through a
// planar grid of that cell size: a pair that close is also that close in the
// plane, so every such pair is a candidate. Events come in the order of the
// loop over all pairs (a, then b > a, by index = by id), and a contact ends
// when its pair is no longer that close, as that loop decided.
void detect_vehicle_collisions(WorldState& w, const WorldConfig& c, std::vector<WorldEvent>& events) {
  const double reach = c.collision_distance;
  std::vector<std::pair<VehicleId, VehicleId>> touching;  // this tick, ascending
  if (reach > 0.0) {  // else (0, negative, NaN) no distance is below it
    PlanarGrid grid(std::isfinite(reach) ? reach : 1.0);
    std::vector<Eigen::Vector2d> planar;
    planar.reserve(w.vehicles.size());
    for (const SimVehicle& v : w.vehicles) planar.emplace_back(v.state.position.head<2>());
    grid.rebuild(planar);
    std::vector<std::size_t> near;
    for (std::size_t a = 0; a < w.vehicles.size(); ++a) {
      near.clear();
      grid.candidates(planar[a], reach, near);
      for (std::size_t b : near) {
        if (b <= a) continue;
        const auto& va = w.vehicles[a];
        const auto& vb = w.vehicles[b];
        const double d = (va.state.position - vb.state.position).norm();
        if (!(d < reach)) continue;
        const auto key = std::make_pair(va.id, vb.id);
        touching.push_back(key);
        if (w.vehicle_contacts.insert(key).second)
          events.push_back({WorldEventKind::kCollisionVehicles, w.time, va.id, vb.id, d});
      }
    }
    std::sort(touching.begin(), touching.end());
  }
  for (auto it = w.vehicle_contacts.begin(); it != w.vehicle_contacts.end();) {
    const bool present = find_vehicle(w, it->first) && find_vehicle(w, it->second);
    if (present && !std::binary_search(touching.begin(), touching.end(), *it)) it = w.vehicle_contacts.erase(it);
    else ++it;
  }
}

void detect_collisions(WorldState& w, const WorldConfig& c, std::vector<WorldEvent>& events) {
  detect_vehicle_collisions(w, c, events);
  for (const SimVehicle& v : w.vehicles) {
    const auto& p = v.state.position;
    const auto& l = c.limits;
    const double outside = std::max({l.x_min - p.x(), p.x() - l.x_max, l.y_min - p.y(), p.y() - l.y_max, p.z() - l.z_max, 0.0});
    if (outside > 0.0) {
      if (w.out_of_bounds.insert(v.id).second) events.push_back({WorldEventKind::kOutOfBounds, w.time, v.id, 0, outside});
    } else {
      w.out_of_bounds.erase(v.id);
    }
    for (const Obstacle& o : w.obstacles) {
      const double clearance = obstacle_clearance(v.state.position.head<2>(), o);
      const auto key = std::make_pair(v.id, static_cast<std::uint32_t>(o.id));
      if (clearance < 0.0) {
        if (w.obstacle_contacts.insert(key).second)
          events.push_back({WorldEventKind::kCollisionObstacle, w.time, v.id, o.id, clearance});
      } else {
        w.obstacle_contacts.erase(key);
      }
    }
  }
}

}  // namespace

std::vector<WorldEvent> advance_tick(WorldState& w, const WorldConfig& c) {
  std::vector<WorldEvent> events;
  update_modes(w, c, events);
  const int steps = c.physics_steps_per_tick();
  const double dt = 1.0 / (c.state_rate_hz * steps);
  const Disturbances& dist = c.disturbances;
  std::normal_distribution<double> normal(0.0, 1.0);
  for (SimVehicle& v : w.vehicles) {
    const QuadInput input = effective_input(v, c);
    for (int s = 0; s < steps; ++s) {
      const bool airborne = v.state.position.z() > 0.0;
      const double descent = -v.state.velocity.z();
      v.state = rk4_step(v.state, input, c.vehicle, dt);
      if (airborne && v.state.position.z() <= 0.0 && descent > 0.5)
        events.push_back({WorldEventKind::kGroundImpact, w.time + (s + 1) * dt, v.id, 0, descent});
      if (dist.wind_acceleration.squaredNorm() > 0 || dist.gust_stddev > 0) {
        // Wind as an extra horizontal acceleration, applied after the step
        // (first-order splitting): a = wind + gust, gust Gauss-Markov.
        if (dist.gust_stddev > 0) {
          const double decay = std::exp(-dt / dist.gust_time_constant);
          const double kick = dist.gust_stddev * std::sqrt(1.0 - decay * decay);
          v.gust = decay * v.gust + kick * Eigen::Vector2d(normal(w.rng), normal(w.rng));
        }
        if (v.state.position.z() > 0.0)
          v.state.velocity.head<2>() += dt * (dist.wind_acceleration + v.gust);
      }
    }
  }
  w.tick += 1;
  w.time = static_cast<double>(w.tick) * c.tick_period();
  detect_collisions(w, c, events);
  return events;
}

QuadState measured_state(WorldState& w, const SimVehicle& v, const WorldConfig& c) {
  QuadState s = v.state;
  const Disturbances& d = c.disturbances;
  if (d.position_noise_stddev > 0 || d.velocity_noise_stddev > 0) {
    std::normal_distribution<double> normal(0.0, 1.0);
    for (int i = 0; i < 3; ++i) s.position[i] += d.position_noise_stddev * normal(w.rng);
    for (int i = 0; i < 3; ++i) s.velocity[i] += d.velocity_noise_stddev * normal(w.rng);
  }
  return s;
}

}  // namespace swarm
