// Formation metrics (the paper's Figs. 6 and 8: L~_ij = L_ijd - L_ij, eq. 16)
// against hand-computed values, and the settle / convergence semantics.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>

#include "core/formation_metrics.hpp"

namespace swarm {
namespace {

// 3-4-5 triangle in the plane (vehicle 3 raised 1 m so planar and 3-D distances differ).
std::map<VehicleId, Eigen::Vector3d> triangle() {
  return {{1, {0, 0, 1}}, {2, {3, 0, 1}}, {3, {0, 4, 2}}};
}

Formation all_pairs(double d12, double d13, double d23) {
  Formation f;
  f.members = {1, 2, 3};
  f.leader = 1;
  f.edges = {{1, 2, d12}, {1, 3, d13}, {2, 3, d23}};
  return f;
}

TEST(ComputeMetrics, HandComputedTriangle) {
  const Formation f = all_pairs(4, 4, 4);
  const std::vector<Obstacle> obstacles{{7, {10, 0}, 1.0}, {8, {0, -3}, 0.5}};
  const FormationMetrics m = compute_metrics(triangle(), f, Vec2(1, 1), obstacles);
  ASSERT_EQ(m.pairs.size(), 3u);
  // Planar distances 3, 4, 5 -> errors 4-3 = 1, 4-4 = 0, 4-5 = -1.
  EXPECT_EQ(m.pairs[0].id_i, 1u);
  EXPECT_EQ(m.pairs[0].id_j, 2u);
  EXPECT_DOUBLE_EQ(m.pairs[0].distance, 3.0);
  EXPECT_DOUBLE_EQ(m.pairs[0].error, 1.0);
  EXPECT_DOUBLE_EQ(m.pairs[1].distance, 4.0);
  EXPECT_DOUBLE_EQ(m.pairs[1].error, 0.0);
  EXPECT_DOUBLE_EQ(m.pairs[2].distance, 5.0);
  EXPECT_DOUBLE_EQ(m.pairs[2].error, -1.0);
  EXPECT_DOUBLE_EQ(m.pairs[2].desired, 4.0);
  EXPECT_DOUBLE_EQ(m.max_error, 1.0);
  EXPECT_NEAR(m.rms_error, std::sqrt(2.0 / 3.0), 1e-15);
  EXPECT_NEAR(m.goal_error, std::sqrt(2.0), 1e-15);  // leader (0, 0) to goal (1, 1)
  EXPECT_DOUBLE_EQ(m.min_separation, 3.0);            // 3-D: 3, sqrt(17), sqrt(26)
  // Clearances: obstacle 7 from (3,0): 7 - 1 = 6; obstacle 8 from (0,0): 3 - 0.5 = 2.5.
  EXPECT_DOUBLE_EQ(m.min_obstacle_clearance, 2.5);
}

TEST(ComputeMetrics, MinSeparationIsThreeDimensional) {
  std::map<VehicleId, Eigen::Vector3d> p{{1, {0, 0, 1}}, {2, {0.3, 0.4, 1}}, {3, {0, 0, 3}}};
  // Planar 1-3 distance is 0, but they are 2 m apart in height.
  Formation f;
  f.members = {1, 2, 3};
  f.leader = 1;
  const FormationMetrics m = compute_metrics(p, f, std::nullopt, {});
  EXPECT_DOUBLE_EQ(m.min_separation, 0.5);
  EXPECT_TRUE(m.pairs.empty());
  EXPECT_EQ(m.max_error, 0.0);
  EXPECT_EQ(m.rms_error, 0.0);
  EXPECT_TRUE(std::isnan(m.goal_error)) << "no goal";
  EXPECT_TRUE(std::isinf(m.min_obstacle_clearance)) << "no obstacles";
}

TEST(ComputeMetrics, MissingVehicleSkipsItsEdges) {
  auto p = triangle();
  p.erase(3);
  const FormationMetrics m = compute_metrics(p, all_pairs(2, 4, 4), Vec2(0, 0), {});
  ASSERT_EQ(m.pairs.size(), 1u);
  EXPECT_DOUBLE_EQ(m.pairs[0].error, -1.0);  // 2 - 3
  EXPECT_DOUBLE_EQ(m.max_error, 1.0);
  EXPECT_DOUBLE_EQ(m.rms_error, 1.0);
  EXPECT_DOUBLE_EQ(m.goal_error, 0.0);
  p.erase(1);  // the leader is gone: goal error unknown
  EXPECT_TRUE(std::isnan(compute_metrics(p, all_pairs(2, 4, 4), Vec2(0, 0), {}).goal_error));
}

TEST(ComputeMetrics, InsideObstacleClearanceIsNegative) {
  std::map<VehicleId, Eigen::Vector3d> p{{1, {0.5, 0, 1}}};
  Formation f;
  f.members = {1};
  f.leader = 1;
  EXPECT_DOUBLE_EQ(compute_metrics(p, f, std::nullopt, {{1, {0, 0}, 2.0}}).min_obstacle_clearance, -1.5);
}

TEST(SettleTracker, LastTimeAboveEachThreshold) {
  SettleTracker t;  // thresholds 0.1, 0.05
  EXPECT_TRUE(std::isnan(t.settle_time(0))) << "no sample yet";
  t.update(0.0, 1.0);
  t.update(1.0, 0.2);
  t.update(2.0, 0.08);  // below 0.1, above 0.05
  t.update(3.0, 0.03);
  t.update(4.0, 0.06);  // above 0.05 again
  t.update(5.0, 0.01);
  EXPECT_DOUBLE_EQ(t.settle_time(0), 1.0);
  EXPECT_DOUBLE_EQ(t.settle_time(1), 4.0);
  EXPECT_TRUE(std::isnan(t.settle_time(2))) << "no such threshold";
  // Exactly at the threshold is not "exceeded"; above it at the latest
  // sample means not settled within it (null in summary.json), not "settled
  // at the end time".
  t.update(6.0, 0.1);
  EXPECT_DOUBLE_EQ(t.settle_time(0), 1.0);
  EXPECT_TRUE(std::isnan(t.settle_time(1))) << "0.1 m > 0.05 m at the latest sample";
  t.update(7.0, 0.04);
  EXPECT_DOUBLE_EQ(t.settle_time(1), 6.0) << "within 0.05 m again from the next sample on";
}

// An unsettled run: the error exceeds both thresholds until its last sample.
TEST(SettleTracker, ExceededAtTheLatestSampleIsNotSettled) {
  SettleTracker t;
  for (double time : {0.0, 4.0, 8.0, 12.0}) t.update(time, 0.5);
  EXPECT_TRUE(std::isnan(t.settle_time(0))) << "not 12.0, the end time";
  EXPECT_TRUE(std::isnan(t.settle_time(1)));
}

TEST(SettleTracker, NeverExceededGivesFirstSampleTime) {
  SettleTracker t;
  t.update(2.5, 0.01);
  t.update(3.0, 0.02);
  EXPECT_DOUBLE_EQ(t.settle_time(0), 2.5);
  EXPECT_DOUBLE_EQ(t.settle_time(1), 2.5);
}

FormationMetrics metrics(double max_error, double goal_error) {
  FormationMetrics m;
  m.max_error = max_error;
  m.goal_error = goal_error;
  return m;
}

TEST(ConvergenceDetector, NeedsToleranceHeldForHoldSeconds) {
  ConvergenceDetector d;
  d.tolerance = 0.05;
  d.hold = 3.0;
  EXPECT_FALSE(d.update(0.0, metrics(0.5, 0.01)));
  EXPECT_FALSE(d.update(1.0, metrics(0.04, 0.01)));  // within since 1.0
  EXPECT_FALSE(d.update(3.9, metrics(0.04, 0.04)));
  EXPECT_TRUE(d.update(4.0, metrics(0.05, 0.05)));   // held 3 s; tolerance inclusive
  EXPECT_TRUE(d.update(10.0, metrics(0.0, 0.0)));    // stays true while within
  EXPECT_FALSE(d.update(10.1, metrics(0.051, 0.0))); // a break resets
  EXPECT_FALSE(d.update(11.0, metrics(0.0, 0.0)));
  EXPECT_FALSE(d.update(13.9, metrics(0.0, 0.0)));
  EXPECT_TRUE(d.update(14.0, metrics(0.0, 0.0)));
}

TEST(ConvergenceDetector, GoalErrorCountsUnlessThereIsNoGoal) {
  ConvergenceDetector d;
  d.tolerance = 0.05;
  d.hold = 0.0;
  EXPECT_FALSE(d.update(0.0, metrics(0.0, 0.2))) << "formation fine, leader off the goal";
  EXPECT_TRUE(d.update(1.0, metrics(0.0, std::numeric_limits<double>::quiet_NaN()))) << "no goal: only the formation";
  EXPECT_FALSE(d.update(2.0, metrics(std::numeric_limits<double>::infinity(), 0.0)));
}

TEST(ConvergenceDetector, SamplesWithoutTheFormationsVehiclesNeverSettle) {
  // A state without vehicles (e.g. decoded by a recorder built against another
  // SwarmState) has max error 0 and no goal error: it must not read as settled.
  Formation f;
  f.leader = 1;
  f.edges = {{1, 2, 2.0}, {1, 3, 2.0}, {2, 3, 2.0}};
  const std::optional<Vec2> goal = Vec2(3, 2);
  const FormationMetrics empty = compute_metrics({}, f, goal, {});
  EXPECT_FALSE(empty.complete);
  const FormationMetrics partial = compute_metrics({{1, {3, 2, 1}}, {2, {5, 2, 1}}}, f, goal, {});
  EXPECT_FALSE(partial.complete) << "vehicle 3 missing";
  EXPECT_TRUE(partial.max_error == 0.0);
  ConvergenceDetector d;
  d.hold = 0.0;
  EXPECT_FALSE(d.update(0.0, empty));
  EXPECT_FALSE(d.update(1.0, partial));
  const FormationMetrics whole =
      compute_metrics({{1, {3, 2, 1}}, {2, {5, 2, 1}}, {3, {4, 2 + std::sqrt(3.0), 1}}}, f, goal, {});
  EXPECT_TRUE(whole.complete);
  EXPECT_TRUE(d.update(2.0, whole));
}

}  // namespace
}  // namespace swarm
