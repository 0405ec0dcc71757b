// Closed loop, in process: a 25-vehicle sparse grid forms without every
// vehicle pulling on every other (issue: sparse shapes for large N).
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "core/inprocess_run.hpp"
#include "core/scenario.hpp"

namespace swarm {
namespace {

TEST(SparseGrid, TwentyFiveVehiclesFormTheGridWithFewNeighboursEach) {
  const Scenario sc = load_scenario(std::string(SWARM_SOURCE_DIR) + "/deploy/scenarios/grid_25_sparse.yaml");
  ASSERT_EQ(sc.vehicles.size(), 25u);
  // Sparse: far fewer constraints than the 300 pairs, at most 8 per vehicle.
  EXPECT_LT(sc.formation.edges.size(), 100u);
  std::map<VehicleId, int> degree;
  for (const auto& e : sc.formation.edges) ++degree[e.id_i], ++degree[e.id_j];
  for (const auto& [id, d] : degree) EXPECT_LE(d, 8) << "vehicle " << id;

  InProcessOptions opt;
  opt.stop_when_settled = true;
  opt.record_every_ticks = 0;
  const RunResult r = run_in_process(sc, opt);
  EXPECT_TRUE(r.settled) << "max error " << r.final_metrics.max_error << " goal error " << r.final_metrics.goal_error;
  EXPECT_LT(r.final_metrics.max_error, 0.05);
  EXPECT_LT(r.final_metrics.goal_error, 0.05);
  EXPECT_TRUE(r.events.empty()) << "collision or failsafe events";
  EXPECT_GT(r.min_separation, 1.0);
  // Rigid: the unconstrained pairs land where the grid puts them too (e.g. the
  // far corners of a 5x5 grid of 2 m: 8 sqrt(2) m apart).
  std::map<VehicleId, Vec2> p;
  for (const auto& v : r.final_vehicles) p[v.id] = v.state.position.head<2>();
  ASSERT_EQ(p.size(), 25u);
  ASSERT_FALSE(desired_distance(sc.formation, 1, 25).has_value()) << "corners are not directly constrained";
  EXPECT_NEAR((p[1] - p[25]).norm(), 8.0 * std::sqrt(2.0), 0.1);
  EXPECT_NEAR((p[5] - p[21]).norm(), 8.0 * std::sqrt(2.0), 0.1);
}

}  // namespace
}  // namespace swarm
