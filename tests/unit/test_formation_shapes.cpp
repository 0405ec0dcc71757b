// Formation shapes checked against geometry: distances between the generated
// points and the rank of the rigidity matrix computed here.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <iostream>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "core/formation.hpp"
#include "core/formation_shapes.hpp"
#include "tests/unit/shape_test_support.hpp"

namespace swarm {
namespace {

using Density = ShapeOptions::Density;

using shape_test::from_distances;
using shape_test::ids;
using shape_test::kCounts;
using shape_test::min_count;

double min_pairwise(const std::vector<Vec2>& p) {
  double best = INFINITY;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) best = std::min(best, (p[i] - p[j]).norm());
  return best;
}

// Point of each member under make_shape's rule: leader at 0, others in order.
std::map<VehicleId, Vec2> placed(const std::vector<VehicleId>& members, VehicleId leader, const std::vector<Vec2>& p) {
  std::map<VehicleId, Vec2> at;
  at[leader] = p[0];
  std::size_t next = 1;
  for (VehicleId id : members)
    if (id != leader) at[id] = p[next++];
  return at;
}

// Rank of the planar rigidity matrix: one row per edge, (x_i - x_j) in the
// columns of i and (x_j - x_i) in those of j. Rank 2N-3 means the only
// infinitesimal motions preserving every edge length are rigid motions.
Eigen::Index rigidity_rank(const Formation& f, const std::map<VehicleId, Vec2>& at) {
  std::map<VehicleId, Eigen::Index> column;
  for (VehicleId id : f.members) column.emplace(id, static_cast<Eigen::Index>(column.size()));
  Eigen::MatrixXd r = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(f.edges.size()), 2 * static_cast<Eigen::Index>(column.size()));
  for (std::size_t k = 0; k < f.edges.size(); ++k) {
    const auto& e = f.edges[k];
    const Vec2 d = at.at(e.id_i) - at.at(e.id_j);
    r.block<1, 2>(static_cast<Eigen::Index>(k), 2 * column.at(e.id_i)) = d.transpose();
    r.block<1, 2>(static_cast<Eigen::Index>(k), 2 * column.at(e.id_j)) = -d.transpose();
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(r);
  svd.setThreshold(1e-9);
  return svd.rank();
}

std::map<VehicleId, std::size_t> neighbour_counts(const Formation& f) {
  std::map<VehicleId, std::size_t> count;
  for (VehicleId id : f.members) count[id] = 0;
  for (const auto& e : f.edges) {
    ++count[e.id_i];
    ++count[e.id_j];
  }
  return count;
}


// --------------------------------------------------------------- points ---

TEST(ShapeNames, ListsTheSixShapes) {
  EXPECT_EQ(shape_names(), (std::vector<std::string>{"line", "delta", "grid", "ring", "wedge", "hexagon"}));
}

TEST(ShapePoints, NearestNeighbourDistanceIsTheSpacingAndLeaderAtOrigin) {
  for (const auto& shape : shape_names())
    for (std::size_t n : kCounts) {
      if (n < min_count(shape)) continue;
      for (double spacing : {2.0, 0.7}) {
        SCOPED_TRACE(shape + " n=" + std::to_string(n) + " spacing=" + std::to_string(spacing));
        const auto p = shape_points(shape, n, spacing);
        ASSERT_EQ(p.size(), n);
        EXPECT_NEAR(min_pairwise(p), spacing, 1e-9);  // also: no two points coincide
        EXPECT_NEAR(p[0].norm(), 0.0, 1e-12);
      }
    }
}

TEST(ShapePoints, DeltaOfThreeIsTheEquilateralTriangle) {
  const auto p = shape_points("delta", 3, 2.0);
  EXPECT_NEAR((p[0] - p[1]).norm(), 2.0, 1e-12);
  EXPECT_NEAR((p[0] - p[2]).norm(), 2.0, 1e-12);
  EXPECT_NEAR((p[1] - p[2]).norm(), 2.0, 1e-12);
}

TEST(ShapePoints, DeltaRowsAreTriangularNumbers) {
  // 10 = 1 + 2 + 3 + 4: a complete triangle whose three corners are 3 spacings apart.
  const auto p = shape_points("delta", 10, 1.0);
  double widest = 0;
  for (const auto& a : p)
    for (const auto& b : p) widest = std::max(widest, (a - b).norm());
  EXPECT_NEAR(widest, 3.0, 1e-9);
  int at_widest = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) at_widest += std::abs((p[i] - p[j]).norm() - 3.0) < 1e-9;
  EXPECT_EQ(at_widest, 3);  // the three sides of the big triangle
}

TEST(ShapePoints, RingIsARegularPolygon) {
  for (std::size_t n : {3u, 4u, 7u, 12u}) {
    const auto p = shape_points("ring", n, 1.5);
    Vec2 centre = Vec2::Zero();
    for (const auto& q : p) centre += q / static_cast<double>(n);
    for (std::size_t k = 0; k < n; ++k) {
      EXPECT_NEAR((p[k] - centre).norm(), (p[0] - centre).norm(), 1e-9);
      EXPECT_NEAR((p[k] - p[(k + 1) % n]).norm(), 1.5, 1e-9);
    }
  }
}

TEST(ShapePoints, WedgeHasTheLeaderAtTheApexAndAlternatingArms) {
  const double s = 2.0;
  const auto p = shape_points("wedge", 9, s);
  for (std::size_t k = 1; k < p.size(); ++k) EXPECT_NEAR(p[k].norm(), static_cast<double>((k + 1) / 2) * s, 1e-9);
  // Odd points on one straight arm, even points on the other, the two arms distinct.
  auto cross = [](const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); };
  for (std::size_t k = 3; k < p.size(); ++k) EXPECT_NEAR(cross(p[k], p[k % 2 == 1 ? 1 : 2]), 0.0, 1e-9);
  EXPECT_GT(std::abs(cross(p[1], p[2])), 1.0);
}

TEST(ShapePoints, HexagonOfSevenIsTheCentreAndOneRing) {
  const auto p = shape_points("hexagon", 7, 2.0);
  for (std::size_t k = 1; k < 7; ++k) EXPECT_NEAR(p[k].norm(), 2.0, 1e-9);
  const auto q = shape_points("hexagon", 19, 2.0);
  for (std::size_t k = 7; k < 19; ++k) EXPECT_GT(q[k].norm(), 2.0 * std::sqrt(3.0) - 1e-9);
}

TEST(ShapePoints, GridOfNineIsThreeByThree) {
  const auto p = shape_points("grid", 9, 1.0);
  std::set<std::pair<long, long>> cells;
  for (const auto& q : p) cells.emplace(std::lround(q.x()), std::lround(q.y()));
  EXPECT_EQ(cells.size(), 9u);
  for (const auto& q : p) {
    EXPECT_NEAR(q.x(), std::round(q.x()), 1e-12);
    EXPECT_NEAR(q.y(), std::round(q.y()), 1e-12);
  }
}

TEST(ShapePoints, RejectsUnknownNamesTooFewPointsAndBadSpacing) {
  try {
    shape_points("blob", 4, 2.0);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("blob"), std::string::npos) << what;
    for (const auto& name : shape_names()) EXPECT_NE(what.find(name), std::string::npos) << what;
  }
  EXPECT_THROW(shape_points("ring", 2, 2.0), std::invalid_argument);
  EXPECT_THROW(shape_points("delta", 2, 2.0), std::invalid_argument);
  EXPECT_THROW(shape_points("line", 1, 2.0), std::invalid_argument);
  EXPECT_THROW(shape_points("grid", 0, 2.0), std::invalid_argument);
  EXPECT_THROW(shape_points("grid", 4, 0.0), std::invalid_argument);
  EXPECT_THROW(shape_points("grid", 4, NAN), std::invalid_argument);
}

// ----------------------------------------------------------- formations ---

TEST(MakeShape, RejectsUnknownNamesAndTooFewMembers) {
  EXPECT_THROW(make_shape("blob", ids(4), 1), std::invalid_argument);
  try {
    make_shape("ring", ids(2), 1);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("at least 3"), std::string::npos) << e.what();
  }
  EXPECT_THROW(make_shape("line", ids(1), 1), std::invalid_argument);
}

TEST(MakeShape, DenseEdgesReproduceThePointDistances) {
  for (const auto& shape : shape_names())
    for (std::size_t n : kCounts) {
      if (n < min_count(shape) || n > 19) continue;
      SCOPED_TRACE(shape + " n=" + std::to_string(n));
      const auto members = ids(n, 11);
      const VehicleId leader = members[n / 2];  // not members[0]: the leader must still take point 0
      const Formation f = make_shape(shape, members, leader, {1.5, Density::kDense});
      EXPECT_EQ(f.name, shape);
      EXPECT_EQ(f.members, members);
      EXPECT_EQ(f.leader, leader);
      EXPECT_EQ(f.gains.k, PairGains{}.k);
      EXPECT_EQ(f.gains.b, PairGains{}.b);
      ASSERT_EQ(f.edges.size(), n * (n - 1) / 2);
      const auto at = placed(members, leader, shape_points(shape, n, 1.5));
      for (const auto& e : f.edges) EXPECT_NEAR(e.distance, (at.at(e.id_i) - at.at(e.id_j)).norm(), 1e-12);
      // Member order within each pair.
      for (const auto& e : f.edges) EXPECT_LT(e.id_i, e.id_j);
    }
}

TEST(MakeShape, EveryGeneratedFormationIsValid) {
  for (const auto& shape : shape_names())
    for (std::size_t n : kCounts) {
      if (n < min_count(shape)) continue;
      for (Density d : {Density::kAuto, Density::kDense, Density::kSparse}) {
        SCOPED_TRACE(shape + " n=" + std::to_string(n) + " density=" + std::to_string(static_cast<int>(d)));
        const auto members = ids(n);
        const auto problems = validate_formation(make_shape(shape, members, members.back(), {2.0, d}), members);
        EXPECT_TRUE(problems.empty()) << problems.front();
      }
    }
}

// Validation checked the triangle inequality only, so four vehicles
// all 2 m apart (a regular tetrahedron, every triangle equilateral) passed.
TEST(ValidateFormation, RefusesDistancesNoPlaneCanHoldAndNamesTheConstraint) {
  const double a = 2.0;
  const Formation tetrahedron =
      from_distances(ids(4), {{1, 2, a}, {1, 3, a}, {1, 4, a}, {2, 3, a}, {2, 4, a}, {3, 4, a}});
  const auto problems = validate_formation(tetrahedron, ids(4));
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("cannot be held in the plane"), std::string::npos) << problems[0];
  EXPECT_NE(problems[0].find("distance "), std::string::npos) << "names a pair: " << problems[0];
  EXPECT_NE(problems[0].find("need 3 dimensions"), std::string::npos) << problems[0];
  // Sparse: a tetrahedron with a fifth vehicle hung from two of its corners.
  const Formation sparse = from_distances(
      ids(5), {{1, 2, a}, {1, 3, a}, {1, 4, a}, {2, 3, a}, {2, 4, a}, {3, 4, a}, {1, 5, a}, {2, 5, a}});
  const auto sparse_problems = validate_formation(sparse, ids(5));
  ASSERT_EQ(sparse_problems.size(), 1u);
  EXPECT_NE(sparse_problems[0].find("cannot be met"), std::string::npos) << sparse_problems[0];
  // The triangle inequality is still named as such.
  const auto triangle = validate_formation(from_distances(ids(3), {{1, 2, 1.0}, {2, 3, 1.0}, {1, 3, 3.0}}), ids(3));
  ASSERT_EQ(triangle.size(), 1u);
  EXPECT_NE(triangle[0].find("triangle inequality"), std::string::npos) << triangle[0];
  // A square given with centimetre-rounded diagonals (2.83 for 2 sqrt 2) is a formation.
  EXPECT_TRUE(validate_formation(from_distances(ids(4), {{1, 2, a}, {2, 3, a}, {3, 4, a}, {1, 4, a}, {1, 3, 2.83},
                                                           {2, 4, 2.83}}),
                                 ids(4))
                  .empty());
}

// The check runs wherever a formation is validated (scenario load, every
// mission change in every process): fast enough for the 100-vehicle grid of
// deploy/scenarios/grid_100.yaml (sparse grid, spacing 2 m). The time is
// printed, not asserted (the machine may be loaded): the thread's CPU time,
// which other work does not inflate, and the wall time. Target: < 50 ms.
double thread_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_nsec) * 1e-6;
}

TEST(ValidateFormation, SparseHundredVehicleGridIsValidAndTimed) {
  const auto members = ids(100);
  const Formation grid = make_shape("grid", members, 1, {2.0, Density::kSparse});
  const double cpu_start = thread_cpu_ms();
  const auto wall_start = std::chrono::steady_clock::now();
  const auto problems = validate_formation(grid, members);
  const double wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - wall_start).count();
  const double cpu_ms = thread_cpu_ms() - cpu_start;
  EXPECT_TRUE(problems.empty()) << problems.front();
  std::cout << "validate_formation(grid of 100, sparse, " << grid.edges.size() << " distances): " << cpu_ms
            << " ms CPU, " << wall_ms << " ms wall\n";
  ::testing::Test::RecordProperty("validate_grid_100_cpu_ms", std::to_string(cpu_ms));
}

TEST(MakeShape, AutoIsDenseUpToNineVehicles) {
  EXPECT_EQ(make_shape("grid", ids(9), 1).edges.size(), 36u);
  EXPECT_LT(make_shape("grid", ids(10), 1).edges.size(), 45u);
}

TEST(MakeShape, SparseFormationsAreRigidWithExactDistances) {
  for (const auto& shape : shape_names())
    for (std::size_t n : kCounts) {
      if (n < min_count(shape)) continue;
      SCOPED_TRACE(shape + " n=" + std::to_string(n));
      const auto members = ids(n);
      const Formation f = make_shape(shape, members, 1, {2.0, Density::kSparse});
      const auto at = placed(members, 1, shape_points(shape, n, 2.0));
      for (const auto& e : f.edges) EXPECT_NEAR(e.distance, (at.at(e.id_i) - at.at(e.id_j)).norm(), 1e-12);
      for (const auto& [id, count] : neighbour_counts(f)) EXPECT_GE(count, 1u) << "vehicle " << id;
      const auto rank = rigidity_rank(f, at);
      if (shape == "line" && n > 2) {
        // Collinear points are never infinitesimally rigid: every edge row
        // lies in the N columns along the line, so N-1 is the most any edge
        // set reaches. The shape is still fixed: each consecutive triple is
        // constrained with a = b + c, which only a straight triple meets.
        EXPECT_EQ(rank, static_cast<Eigen::Index>(n - 1));
        for (VehicleId i = 1; i + 2 <= n; ++i) {
          ASSERT_TRUE(desired_distance(f, i, i + 1) && desired_distance(f, i + 1, i + 2) && desired_distance(f, i, i + 2));
          EXPECT_NEAR(*desired_distance(f, i, i + 2), *desired_distance(f, i, i + 1) + *desired_distance(f, i + 1, i + 2), 1e-12);
        }
      } else {
        EXPECT_EQ(rank, static_cast<Eigen::Index>(2 * n - 3));
      }
    }
}

// Followers keep a few neighbours; the leader is bound to every member (so
// that every vehicle feels the goal, eq. 21).
std::size_t max_follower_neighbours(const Formation& f) {
  std::size_t m = 0;
  for (const auto& [id, c] : neighbour_counts(f))
    if (id != f.leader) m = std::max(m, c);
  return m;
}

TEST(MakeShape, SparseKeepsNeighbourCountsSmall) {
  const Formation grid = make_shape("grid", ids(25), 1, {2.0, Density::kSparse});
  // Interior vehicles: 4 lattice neighbours plus 4 diagonals, plus the leader.
  EXPECT_EQ(max_follower_neighbours(grid), 9u);
  // 5x5: 2*5*4 sides, 2*4*4 diagonals; the leader (a corner: 2 sides, 1
  // diagonal) gets 24 - 3 more.
  EXPECT_EQ(grid.edges.size(), 40u + 32u + 21u);
  EXPECT_EQ(neighbour_counts(grid).at(1), 24u);
  const Formation hexagon = make_shape("hexagon", ids(19), 1, {2.0, Density::kSparse});
  EXPECT_LE(max_follower_neighbours(hexagon), 13u);
  EXPECT_LT(hexagon.edges.size(), 19u * 18u / 2u / 2u + 18u);
  for (const auto& shape : shape_names()) {
    SCOPED_TRACE(shape);
    const Formation f = make_shape(shape, ids(37), 1, {2.0, Density::kSparse});
    EXPECT_LE(max_follower_neighbours(f), 13u);
    if (shape != "line") {
      EXPECT_EQ(neighbour_counts(f).at(1), 36u);
    }
  }
}

}  // namespace
}  // namespace swarm
