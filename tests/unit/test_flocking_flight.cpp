// Olfati-Saber's flocking flown by the quadrotor model through the law seam
// (core/control_law.hpp) in process: the collective potential V of the paper
// (core/flocking.hpp lattice_energy) must not increase along the flight, the
// flock must end as a quasi alpha-lattice (every neighbour pair within r at
// d +- delta) and, with a goal and an obstacle, bring its centre to the goal
// without a collision or an obstacle entry.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/flocking.hpp"
#include "core/inprocess_run.hpp"
#include "core/scenario.hpp"

namespace swarm {
namespace {

const std::string kFlock = R"(
name: flock
vehicles:
  - {id: 1, position: [0.0, 0.0, 1]}
  - {id: 2, position: [1.6, 0.3, 1]}
  - {id: 3, position: [0.4, 1.7, 1]}
  - {id: 4, position: [-1.3, 1.1, 1]}
  - {id: 5, position: [-1.0, -1.5, 1]}
  - {id: 6, position: [1.2, -1.4, 1]}
  - {id: 7, position: [2.9, 1.6, 1]}
formation: {shape: hexagon, spacing: 2}
controller:
  law: flocking
  flocking: {lattice_distance_m: 2.0}
)";

std::vector<Vec2> planar(const std::vector<VehicleSnapshot>& vehicles) {
  std::vector<Vec2> q;
  for (const auto& v : vehicles) q.push_back(v.state.position.head<2>());
  return q;
}

// max over pairs closer than r of | |q_j - q_i| - d |, m (the quasi alpha-lattice's delta).
double lattice_deviation(const std::vector<Vec2>& q, const FlockingParams& p) {
  double worst = 0;
  for (std::size_t i = 0; i < q.size(); ++i)
    for (std::size_t j = i + 1; j < q.size(); ++j) {
      const double distance = (q[j] - q[i]).norm();
      if (distance < p.range_ratio * p.lattice_distance) worst = std::max(worst, std::abs(distance - p.lattice_distance));
    }
  return worst;
}

std::size_t collisions(const RunResult& r) {
  std::size_t n = 0;
  for (const auto& e : r.events)
    n += e.kind == WorldEventKind::kCollisionVehicles || e.kind == WorldEventKind::kCollisionObstacle;
  return n;
}

TEST(FlockingFlight, CollectivePotentialDecreasesToAQuasiAlphaLattice) {
  const Scenario sc = parse_scenario(kFlock, "<flock>");
  ASSERT_EQ(sc.controller.law, ControlLawKind::kFlocking);
  InProcessOptions opt;
  opt.duration_s = 40;
  opt.record_every_ticks = 25;  // 0.25 s
  const RunResult r = run_in_process(sc, opt);
  ASSERT_GT(r.samples.size(), 100u);
  const FlockingParams& p = sc.controller.flocking;
  const double v0 = lattice_energy(planar(r.samples.front().vehicles), p);
  double previous = v0, largest_rise = 0;
  for (const auto& s : r.samples) {
    const double v = lattice_energy(planar(s.vehicles), p);
    largest_rise = std::max(largest_rise, v - previous);
    previous = v;
  }
  const double v_end = previous;
  // The pair-at-r floor: every pair beyond r adds psi_alpha(r_alpha) however well formed.
  const double far_pair = psi_alpha(sigma_norm(p.range_ratio * p.lattice_distance, p.sigma_epsilon), p);
  std::printf("V: %.4f -> %.4f (largest rise between samples %.2e, a pair beyond r adds %.4f)\n", v0, v_end,
              largest_rise, far_pair);
  EXPECT_LT(v_end, 0.5 * v0);
  // The quadrotor is not the paper's double integrator (its loops lag the
  // command), so V may rise a little between samples: at most 1% of V(0); measured 0.49%.
  EXPECT_LE(largest_rise, 1e-2 * v0);
  const double delta = lattice_deviation(planar(r.final_vehicles), p);
  std::printf("quasi alpha-lattice: max | |q_ij| - d | over neighbours = %.3f m\n", delta);
  EXPECT_LT(delta, 0.1 * p.lattice_distance);
  EXPECT_EQ(collisions(r), 0u);
  for (const auto& v : r.final_vehicles) EXPECT_LT(v.state.velocity.head<2>().norm(), 0.05) << "vehicle " << v.id;
}

TEST(FlockingFlight, TheFlockReachesTheGoalPastAnObstacleWithoutContact) {
  const Scenario sc = parse_scenario(kFlock + "goal: {x: 16, y: 3}\nobstacles:\n  - {id: 1, x: 8, y: 1.5, radius: 0.8}\n",
                                     "<flock to goal>");
  InProcessOptions opt;
  opt.duration_s = 320;
  opt.record_every_ticks = 0;
  const RunResult r = run_in_process(sc, opt);
  Vec2 centre = Vec2::Zero();
  for (const auto& v : r.final_vehicles) centre += v.state.position.head<2>();
  centre /= static_cast<double>(r.final_vehicles.size());
  const double delta = lattice_deviation(planar(r.final_vehicles), sc.controller.flocking);
  std::printf("centre %.3f m from the goal, min separation %.3f m, min obstacle clearance %.3f m, delta %.3f m\n",
              (centre - Vec2(16, 3)).norm(), r.min_separation, r.min_obstacle_clearance, delta);
  EXPECT_EQ(collisions(r), 0u);
  EXPECT_LT((centre - Vec2(16, 3)).norm(), 0.3);
  EXPECT_GT(r.min_obstacle_clearance, 0.0);
  // Every agent is pulled to the same goal: the lattice is compressed a little.
  EXPECT_LT(delta, 0.2 * sc.controller.flocking.lattice_distance);
}

}  // namespace
}  // namespace swarm
