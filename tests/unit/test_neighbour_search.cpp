// The per-tick searches through the planar grid decide exactly what the loops
// over all vehicles decided: the same command, forces and errors bit for bit
// from agent_cycle on random swarms (dense and sparse, fast closing pairs
// beyond the safety range, failsafe and waiting vehicles, bending rows), and
// the same collision events in the same order with the same contacts from the
// world. The all-pairs references are the loops the product ran before the
// grid, kept here only.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "core/agent_cycle.hpp"
#include "core/formation_shapes.hpp"
#include "core/world.hpp"

namespace swarm {
namespace {

// agent_cycle before the grid: every vehicle of the state is a neighbour.
AgentCycleResult all_pairs_agent_cycle(VehicleId self, const std::vector<VehicleSnapshot>& vehicles,
                                       const LocalFormation& formation, const std::optional<Vec2>& goal,
                                       const std::vector<Obstacle>& obstacles, const ControllerConfig& config) {
  AgentCycleResult out;
  const VehicleSnapshot* me = nullptr;
  std::vector<Neighbour> neighbours;
  std::vector<SafetyNeighbour> safety_neighbours;
  for (const auto& v : vehicles) {
    if (v.id == self) { me = &v; continue; }
    const bool cooperative = v.mode != VehicleMode::kFailsafe;
    if (!cooperative && std::binary_search(formation.constrained.begin(), formation.constrained.end(),
                                           ConstrainedNeighbour{v.id, 0.0, 0.0},
                                           [](const auto& a, const auto& b) { return a.id < b.id; }))
      ++out.neighbours_lost;
    neighbours.push_back({v.id, v.state.position.head<2>(), cooperative});
    safety_neighbours.push_back({v.state.position.head<2>(), v.state.velocity.head<2>(), v.mode == VehicleMode::kActive});
  }
  if (!me) return out;
  out.self_found = true;
  const Vec2 position = me->state.position.head<2>();
  out.forces = total_force(position, neighbours, formation, goal, obstacles, config.obstacle);
  const SafetyResult safe = safety_filter(position, me->state.velocity.head<2>(), out.forces.total, safety_neighbours,
                                          obstacles, config.position, config.safety);
  out.forces.safety = safe.force - out.forces.total;
  out.forces.safety_active = safe.active;
  out.forces.total = safe.force;
  out.command = position_control(me->state, out.forces.total, config);
  return out;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool same_bits(const Vec2& a, const Vec2& b) { return same_bits(a.x(), b.x()) && same_bits(a.y(), b.y()); }

void expect_identical(const AgentCycleResult& want, const AgentCycleResult& got, const std::string& where) {
  EXPECT_EQ(want.self_found, got.self_found) << where;
  EXPECT_EQ(want.neighbours_lost, got.neighbours_lost) << where;
  EXPECT_TRUE(same_bits(want.command.thrust, got.command.thrust)) << where;
  EXPECT_TRUE(same_bits(want.command.tau_theta, got.command.tau_theta)) << where;
  EXPECT_TRUE(same_bits(want.command.tau_phi, got.command.tau_phi)) << where;
  EXPECT_TRUE(same_bits(want.command.tau_psi, got.command.tau_psi)) << where;
  const ForceBreakdown &a = want.forces, &b = got.forces;
  EXPECT_TRUE(same_bits(a.formation, b.formation) && same_bits(a.avoidance, b.avoidance) && same_bits(a.bending, b.bending) &&
              same_bits(a.goal, b.goal) && same_bits(a.obstacle, b.obstacle) && same_bits(a.total, b.total) &&
              same_bits(a.safety, b.safety))
      << where << ": total " << a.total.transpose() << " vs " << b.total.transpose();
  EXPECT_EQ(a.safety_active, b.safety_active) << where;
  ASSERT_EQ(a.errors.size(), b.errors.size()) << where;
  for (std::size_t k = 0; k < a.errors.size(); ++k)
    EXPECT_TRUE(a.errors[k].neighbour == b.errors[k].neighbour && same_bits(a.errors[k].error, b.errors[k].error)) << where;
}

struct RandomSwarm {
  std::vector<VehicleSnapshot> vehicles;
  Formation formation;
  std::vector<Obstacle> obstacles;
};

// `spacing` sets the density; speeds up to `top_speed` in random directions,
// so some pairs close fast from beyond the safety range.
RandomSwarm random_swarm(std::mt19937_64& rng, std::size_t count, double spacing, double top_speed) {
  RandomSwarm s;
  std::vector<VehicleId> ids;
  for (std::size_t i = 0; i < count; ++i) ids.push_back(static_cast<VehicleId>(3 * i + 2));  // gaps in the ids
  const auto layout = shape_points("grid", count, spacing);
  std::uniform_real_distribution<double> jitter(-0.45 * spacing, 0.45 * spacing), unit(0.0, 1.0);
  std::uniform_int_distribution<int> mode(0, 9);
  for (std::size_t i = 0; i < count; ++i) {
    VehicleSnapshot v;
    v.id = ids[i];
    v.state.position = {layout[i].x() + jitter(rng), layout[i].y() + jitter(rng), 1.0 + 0.2 * unit(rng)};
    const double heading = 6.283185307179586 * unit(rng), speed = top_speed * unit(rng);
    v.state.velocity = {speed * std::cos(heading), speed * std::sin(heading), 0.1 * (unit(rng) - 0.5)};
    v.state.euler = {0.05 * (unit(rng) - 0.5), 0.05 * (unit(rng) - 0.5), 0.1 * (unit(rng) - 0.5)};
    const int m = mode(rng);
    v.mode = m == 0 ? VehicleMode::kFailsafe : m == 1 ? VehicleMode::kWaiting : VehicleMode::kActive;
    s.vehicles.push_back(v);
  }
  ShapeOptions options;
  options.density = count <= 9 ? ShapeOptions::Density::kDense : ShapeOptions::Density::kSparse;
  s.formation = make_shape("grid", ids, ids.front(), options);
  if (unit(rng) < 0.5) s.obstacles.push_back({7, layout[count / 2] + Vec2(0.3 * spacing, 0.5 * spacing), 0.4});
  return s;
}

TEST(NeighbourSearch, AgentCycleThroughTheGridEqualsTheAllPairsLoopBitForBit) {
  std::mt19937_64 rng(2026);
  int safety_engaged = 0;
  for (int trial = 0; trial < 42; ++trial) {
    const std::size_t count = std::vector<std::size_t>{2, 3, 7, 10, 30, 64, 150}[static_cast<std::size_t>(trial) % 7];
    // Dense crowds only for the smaller swarms: the safety QP grows with the square of the constraints.
    const double spacing = std::vector<double>{0.5, 1.2, 2.0, 4.0, 9.0}[static_cast<std::size_t>(trial) % 5] * (count > 30 ? 2.0 : 1.0);
    const double top_speed = std::vector<double>{0.0, 1.0, 3.0, 6.0}[static_cast<std::size_t>(trial) % 4];
    const RandomSwarm s = random_swarm(rng, count, spacing, top_speed);
    ControllerConfig config;
    if (trial % 7 == 3) config.safety.enabled = false;
    if (trial % 7 == 5) config.safety.braking_deceleration = 0.0;  // no braking term: the radius is range + lookahead |v|
    const std::optional<Vec2> goal = trial % 3 == 0 ? std::nullopt : std::optional<Vec2>(Vec2(5.0, 3.0));
    const SwarmNeighbourhood swarm(s.vehicles, config);
    for (VehicleId self : s.formation.members) {
      const LocalFormation local = local_formation(s.formation, self, config.gain_normalisation, config.bending);
      const AgentCycleResult want = all_pairs_agent_cycle(self, s.vehicles, local, goal, s.obstacles, config);
      expect_identical(want, agent_cycle(self, swarm, local, goal, s.obstacles, config),
                       "trial " + std::to_string(trial) + ", vehicle " + std::to_string(self));
      expect_identical(want, agent_cycle(self, s.vehicles, local, goal, s.obstacles, config), "vector overload");
      if (want.forces.safety_active > 0) ++safety_engaged;
    }
    // A vehicle that is not in the state: nothing commanded, as before.
    const LocalFormation stranger = local_formation(s.formation, 1, config.gain_normalisation, config.bending);
    expect_identical(all_pairs_agent_cycle(1, s.vehicles, stranger, goal, s.obstacles, config),
                     agent_cycle(1, swarm, stranger, goal, s.obstacles, config), "absent vehicle");
  }
  EXPECT_GT(safety_engaged, 100) << "the random swarms must engage the safety layer often, or this compares little";
}

// A pair closing at 2 x 3 m/s from 20 m, far beyond the 6 m range: the filter
// already takes the other in (its barrier distance is within range), so the
// search must reach it, and does.
TEST(NeighbourSearch, FastClosingPairBeyondTheRangeIsTakenIn) {
  ControllerConfig config;
  std::vector<VehicleSnapshot> vehicles(2);
  vehicles[0].id = 1;
  vehicles[0].state.position = {0, 0, 1};
  vehicles[0].state.velocity = {3, 0, 0};
  vehicles[1].id = 2;
  vehicles[1].state.position = {20, 0.2, 1};
  vehicles[1].state.velocity = {-3, 0, 0};
  for (auto& v : vehicles) v.mode = VehicleMode::kActive;
  // Enough other vehicles far away that the grid does not return everyone.
  for (VehicleId id = 3; id < 40; ++id) {
    VehicleSnapshot far;
    far.id = id;
    far.mode = VehicleMode::kActive;
    far.state.position = {-200.0 - 10.0 * id, 100.0, 1};
    vehicles.push_back(far);
  }
  Formation lone;
  lone.members = {1};
  lone.leader = 1;
  const LocalFormation local = local_formation(lone, 1);
  const SafetyResult alone = safety_filter(vehicles[0].state.position.head<2>(), vehicles[0].state.velocity.head<2>(),
                                           Vec2(3.0 / force_to_velocity_gain(config.position), 0.0),
                                           {{vehicles[1].state.position.head<2>(), vehicles[1].state.velocity.head<2>(), true}},
                                           {}, config.position, config.safety);
  ASSERT_LT(alone.min_barrier, 1e9) << "the filter must consider the pair at 20 m (barrier distance within range)";
  EXPECT_GT(safety_search_radius(config.safety, 6.0), 20.0);
  const SwarmNeighbourhood swarm(vehicles, config);
  expect_identical(all_pairs_agent_cycle(1, vehicles, local, std::nullopt, {}, config),
                   agent_cycle(1, swarm, local, std::nullopt, {}, config), "fast pair");
}

// detect_collisions before the grid, on the world's positions after a tick.
std::vector<WorldEvent> all_pairs_collisions(const WorldState& w, const WorldConfig& c,
                                             std::set<std::pair<VehicleId, VehicleId>>& contacts) {
  std::vector<WorldEvent> events;
  for (std::size_t a = 0; a < w.vehicles.size(); ++a)
    for (std::size_t b = a + 1; b < w.vehicles.size(); ++b) {
      const auto& va = w.vehicles[a];
      const auto& vb = w.vehicles[b];
      const double d = (va.state.position - vb.state.position).norm();
      const auto key = std::make_pair(va.id, vb.id);
      if (d < c.collision_distance) {
        if (contacts.insert(key).second) events.push_back({WorldEventKind::kCollisionVehicles, w.time, va.id, vb.id, d});
      } else {
        contacts.erase(key);
      }
    }
  return events;
}

TEST(NeighbourSearch, CollisionsThroughTheGridAreTheAllPairsEventsInOrder) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> step(-0.15, 0.15);
  WorldConfig config;
  config.physics_rate_hz = 100.0;  // one step per tick: positions move mostly by the random walk below
  config.limits = {-5, 5, -5, 5, 0, 50};  // some vehicles wander outside: still checked
  std::vector<std::pair<VehicleId, QuadState>> initial;
  for (VehicleId id = 1; id <= 150; ++id) {
    QuadState s;
    s.position = {std::uniform_real_distribution<double>(-6, 6)(rng), std::uniform_real_distribution<double>(-6, 6)(rng), 1.0};
    initial.emplace_back(id * 2, s);
  }
  WorldState world = make_world(initial, config);
  std::set<std::pair<VehicleId, VehicleId>> reference_contacts;
  int collisions = 0;
  for (int tick = 0; tick < 300; ++tick) {
    for (auto& v : world.vehicles) {
      v.state.position += Eigen::Vector3d(step(rng), step(rng), 0.3 * step(rng));
      v.state.velocity.setZero();
      if (tick % 50 == 7) v.state.position.x() = std::round(v.state.position.x() / 0.3) * 0.3;  // on cell borders
    }
    if (tick == 100) world.vehicles[5].state.position = world.vehicles[6].state.position;  // coincident
    std::vector<WorldEvent> got;
    for (const auto& e : advance_tick(world, config))
      if (e.kind == WorldEventKind::kCollisionVehicles) got.push_back(e);
    const auto want = all_pairs_collisions(world, config, reference_contacts);
    ASSERT_EQ(got.size(), want.size()) << "tick " << tick;
    for (std::size_t k = 0; k < got.size(); ++k) {
      EXPECT_EQ(got[k].vehicle, want[k].vehicle) << "tick " << tick;
      EXPECT_EQ(got[k].other, want[k].other) << "tick " << tick;
      EXPECT_TRUE(same_bits(got[k].distance, want[k].distance)) << "tick " << tick;
    }
    ASSERT_EQ(world.vehicle_contacts, reference_contacts) << "tick " << tick;
    collisions += static_cast<int>(got.size());
  }
  EXPECT_GT(collisions, 50) << "the random walk must collide often, or this compares little";
}

}  // namespace
}  // namespace swarm
