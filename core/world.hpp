#pragma once
// The simulated world: every vehicle's dynamics at a fixed physics step, the
// zero-order hold of commands, the command-timeout failsafe, disturbances and
// collision detection. Pure (no DDS, no clock): sim_world and the in-process
// runner drive it the same way, so a lockstep DDS run reproduces an in-process
// run bit for bit.
#include <cstdint>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "core/formation_controller.hpp"
#include "core/quadrotor_dynamics.hpp"
#include "core/vehicle_mode.hpp"

namespace swarm {

struct WorldLimits {
  double x_min = -50, x_max = 50;  // m
  double y_min = -50, y_max = 50;  // m
  double z_min = 0, z_max = 50;    // m
  bool contains(double x, double y) const { return x >= x_min && x <= x_max && y >= y_min && y <= y_max; }
};

// Wind (constant plus gusts) and state-measurement noise; all zero by default.
struct Disturbances {
  Eigen::Vector2d wind_acceleration = Eigen::Vector2d::Zero();  // constant, m/s^2 on every vehicle
  double gust_stddev = 0.0;        // m/s^2, std of a first-order Gauss-Markov gust
  double gust_time_constant = 2.0; // s
  double position_noise_stddev = 0.0;  // m, added to published positions
  double velocity_noise_stddev = 0.0;  // m/s, added to published velocities
  std::uint64_t seed = 1;
  bool any() const {
    return wind_acceleration.squaredNorm() > 0 || gust_stddev > 0 || position_noise_stddev > 0 ||
           velocity_noise_stddev > 0;
  }
};

struct WorldConfig {
  double physics_rate_hz = 1000.0;   // RK4 steps per second
  double state_rate_hz = 100.0;      // published states (and lockstep ticks) per second
  double command_timeout_s = 0.5;    // older commands: failsafe
  double collision_distance = 0.3;   // m, vehicle-vehicle (3-D centre distance)
  WorldLimits limits;
  VehicleParams vehicle;
  ControllerConfig failsafe;         // gains for the failsafe: brake to a hover (brake_to_hover)
  Disturbances disturbances;
  int physics_steps_per_tick() const;  // physics_rate / state_rate, >= 1
  double tick_period() const { return 1.0 / state_rate_hz; }
};

struct SimVehicle {
  VehicleId id = 0;
  QuadState state;
  QuadInput command;                 // zero-order hold of the latest command
  double last_command_time = -1.0;   // sim s; < 0: never
  VehicleMode mode = VehicleMode::kWaiting;
  double hold_altitude = 0.0;        // m, failsafe / waiting altitude
  Eigen::Vector2d gust = Eigen::Vector2d::Zero();
};

enum class WorldEventKind {
  kCollisionVehicles,
  kCollisionObstacle,
  kFailsafeEnter,
  kFailsafeExit,
  kOutOfBounds,    // left the world limits; distance = how far outside, m
  kGroundImpact,   // touched the ground descending faster than 0.5 m/s; distance = that speed
};

// What the run statistics count as a collision (summary.json and
// sim_stats.json `collisions`): vehicles closer than the collision distance,
// a vehicle inside an obstacle, a hard ground impact.
constexpr bool is_collision(WorldEventKind kind) {
  return kind == WorldEventKind::kCollisionVehicles || kind == WorldEventKind::kCollisionObstacle ||
         kind == WorldEventKind::kGroundImpact;
}

struct WorldEvent {
  WorldEventKind kind;
  double time = 0;          // sim s
  VehicleId vehicle = 0;
  std::uint32_t other = 0;  // vehicle or obstacle id
  double distance = 0;      // m
};

struct WorldState {
  std::uint64_t tick = 0;
  double time = 0.0;        // sim s
  std::vector<SimVehicle> vehicles;  // sorted by id
  std::vector<Obstacle> obstacles;
  std::set<std::pair<VehicleId, VehicleId>> vehicle_contacts;   // ongoing, to report entry once
  std::set<std::pair<VehicleId, std::uint32_t>> obstacle_contacts;
  std::set<VehicleId> out_of_bounds;
  std::mt19937_64 rng{1};
};

// Vehicles at their initial poses, at rest.
WorldState make_world(const std::vector<std::pair<VehicleId, QuadState>>& initial, const WorldConfig& config);

SimVehicle* find_vehicle(WorldState& world, VehicleId id);

// Zero-order hold: the command applies from now until the next one.
void apply_command(WorldState& world, VehicleId id, const QuadInput& command);

// Integrate one state period (physics_steps_per_tick RK4 steps), then update
// failsafe modes and detect collisions. Returns the events of this tick.
std::vector<WorldEvent> advance_tick(WorldState& world, const WorldConfig& config);

// What a sensor would report: the true state plus configured noise (uses world.rng).
QuadState measured_state(WorldState& world, const SimVehicle& vehicle, const WorldConfig& config);

}  // namespace swarm
