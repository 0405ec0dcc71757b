// Swarms beyond what one DDS sample carries, in one process: the scenario
// parser takes more than 256 vehicles (the wire bound is checked where DDS
// starts: sim_world and agent), and 1000 vehicles fly a lattice formation for
// a few simulated seconds in seconds of CPU (the per-tick searches go through
// core/spatial_grid), with no collision and every pair kept apart. CPU per
// vehicle-tick at 10..1000 vehicles is measured by bench/inprocess_scale, not
// here (a timing assertion would not survive a CPU hog).
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "core/inprocess_run.hpp"
#include "core/scenario.hpp"

namespace swarm {
namespace {

constexpr double kLattice = 2.6;  // m, start spacing (as bench/make_grid_scenarios.py)

// `count` vehicles on a square lattice, a three-vehicle delta as the formation
// (cheap to validate; the other vehicles only avoid one another).
std::string lattice_yaml(int count) {
  const int columns = static_cast<int>(std::ceil(std::sqrt(count)));
  const double half = columns * kLattice + 20.0;
  std::ostringstream y;
  y << "name: lattice_" << count << "\n"
    << "world: {limits: {x: [" << -half << ", " << half << "], y: [" << -half << ", " << half << "], z: [0, 20]}}\n"
    << "vehicles:\n";
  for (int k = 0; k < count; ++k)
    y << "  - {id: " << k + 1 << ", position: [" << -(k / columns) * kLattice << ", " << (k % columns) * kLattice << ", 0]}\n";
  y << "formation: {members: [1, 2, 3], leader: 1, shape: delta, spacing: " << kLattice << "}\n";
  return y.str();
}

TEST(SwarmScale, ScenarioParserTakesMoreVehiclesThanTheWireCarries) {
  const Scenario sc = parse_scenario(lattice_yaml(300));
  EXPECT_EQ(sc.vehicles.size(), 300u);  // refused with "at most 256 vehicles" before
}

TEST(SwarmScale, ThousandVehiclesFlyALatticeWithoutCollision) {
  Scenario sc = parse_scenario(lattice_yaml(1000));
  // Every vehicle bound to its right and its rear lattice neighbour at the
  // start spacing, the leader pulled to a goal 6 m ahead, 4 m left: edges
  // given directly, so no shape is resolved (that is set-up, O(N^3) for a
  // sparse shape of 1000, not per tick).
  const int columns = static_cast<int>(std::ceil(std::sqrt(1000)));
  Formation& f = sc.formation;
  f.name = "lattice";
  f.members = sc.vehicle_ids();
  f.leader = 1;
  f.edges.clear();
  f.layout.clear();
  for (int k = 0; k < 1000; ++k) {
    if ((k + 1) % columns != 0 && k + 1 < 1000) f.edges.push_back({static_cast<VehicleId>(k + 1), static_cast<VehicleId>(k + 2), kLattice});
    if (k + columns < 1000) f.edges.push_back({static_cast<VehicleId>(k + 1), static_cast<VehicleId>(k + 1 + columns), kLattice});
  }
  sc.goal = Vec2(6.0, 4.0);
  sc.controller.bending.enabled = false;  // a lattice of bound rows; bending is flown in test_bending_flight
  InProcessOptions options;
  options.duration_s = 3.0;
  options.record_every_ticks = 0;
  double min_separation = 1e9;
  std::uint64_t ticks = 0;
  options.on_tick = [&](double, const FormationMetrics& m) {
    min_separation = std::min(min_separation, m.min_separation);
    EXPECT_TRUE(m.complete);
    ++ticks;
  };
  const RunResult r = run_in_process(sc, options);
  EXPECT_EQ(ticks, 301u);
  for (const WorldEvent& e : r.events) {
    EXPECT_NE(e.kind, WorldEventKind::kCollisionVehicles) << "t=" << e.time << " " << e.vehicle << "-" << e.other;
    EXPECT_NE(e.kind, WorldEventKind::kFailsafeEnter) << "t=" << e.time << " vehicle " << e.vehicle;
  }
  EXPECT_GT(min_separation, sc.world.collision_distance);
  EXPECT_GT(min_separation, 2.0) << "the lattice starts 2.6 m apart and holds its spacing";
  // The swarm took off (z = 0 at start) and the leader moved towards the goal.
  std::size_t airborne = 0;
  for (const auto& v : r.final_vehicles) airborne += v.state.position.z() > 0.5 && v.mode == VehicleMode::kActive;
  EXPECT_EQ(airborne, 1000u);
  EXPECT_LT((r.final_vehicles.front().state.position.head<2>() - *sc.goal).norm(), (Vec2::Zero() - *sc.goal).norm());
}

}  // namespace
}  // namespace swarm
