// The planar grid's queries against the loop over all points: every point
// within the radius is a candidate (never a miss), on random sets and on the
// boundary cases (a pair exactly one cell apart, points far outside any world,
// non-finite coordinates, coincident points); the minimum pair distance equals
// the all-pairs minimum bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <set>

#include "core/spatial_grid.hpp"

namespace swarm {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

std::vector<std::size_t> query(const PlanarGrid& grid, const Vector2d& centre, double radius) {
  std::vector<std::size_t> out;
  grid.candidates(centre, radius, out);
  return out;
}

// The contract: ascending, no repeats, a superset of the exact disc.
void expect_covers(const std::vector<Vector2d>& points, const PlanarGrid& grid, const Vector2d& centre, double radius) {
  const auto got = query(grid, centre, radius);
  for (std::size_t k = 1; k < got.size(); ++k) ASSERT_LT(got[k - 1], got[k]) << "not ascending or repeated";
  const std::set<std::size_t> found(got.begin(), got.end());
  for (std::size_t i = 0; i < points.size(); ++i)
    if ((points[i] - centre).norm() <= radius) {
      EXPECT_TRUE(found.count(i)) << "missed point " << i << " at " << points[i].transpose() << ", distance "
                                  << (points[i] - centre).norm() << " <= " << radius;
    }
}

double brute_min_pair(const std::vector<Vector3d>& p) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t a = 0; a < p.size(); ++a)
    for (std::size_t b = a + 1; b < p.size(); ++b) best = std::min(best, (p[a] - p[b]).norm());
  return best;
}

TEST(PlanarGrid, RandomSetsNeverMissAPointWithinTheRadius) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    std::uniform_real_distribution<double> extent(1.0, 200.0);
    const double half = extent(rng);
    std::uniform_real_distribution<double> coordinate(-half, half);
    std::uniform_int_distribution<int> count(0, 300);
    std::vector<Vector2d> points(static_cast<std::size_t>(count(rng)));
    for (auto& p : points) p = {coordinate(rng), coordinate(rng)};
    const double cell = std::uniform_real_distribution<double>(0.1, 10.0)(rng);
    PlanarGrid grid(cell);
    grid.rebuild(points);
    for (int q = 0; q < 20; ++q) {
      const Vector2d centre(coordinate(rng), coordinate(rng));
      expect_covers(points, grid, centre, std::uniform_real_distribution<double>(0.0, 3.0 * cell)(rng));
      // Centred on a point of the set, as every neighbour search is.
      if (!points.empty()) expect_covers(points, grid, points[static_cast<std::size_t>(q) % points.size()], cell);
    }
  }
}

TEST(PlanarGrid, PairsExactlyOneCellApartAreCandidates) {
  for (double cell : {0.3, 1.0, 6.0, 0.1}) {
    // On cell borders, one cell apart along x, y and the diagonal, and at
    // large coordinates where a cell is few ulps wide in relative terms.
    for (double base : {0.0, -cell, 3.0 * cell, 1e6 * cell, -12345.678}) {
      const std::vector<Vector2d> points{{base, base}, {base + cell, base}, {base, base + cell}, {base - cell, base},
                                         {base + cell, base + cell}, {base + 2.0 * cell, base}};
      PlanarGrid grid(cell);
      grid.rebuild(points);
      for (const auto& p : points) {
        expect_covers(points, grid, p, cell);
        expect_covers(points, grid, p, (points[0] - points[1]).norm());  // the computed distance itself
      }
    }
  }
}

TEST(PlanarGrid, FarAndNonFinitePointsAreCandidatesOfEveryQuery) {
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<Vector2d> points{{0, 0}, {1e12, 0}, {0, -1e300}, {nan, 0}, {inf, 1}, {-inf, -inf}, {0.5, 0}, {500, 500}};
  // More points than a 3x3 query has cells (a smaller set is returned whole).
  for (int k = 0; k < 10; ++k) points.emplace_back(-100.0 - k, 50.0);
  PlanarGrid grid(1.0);
  grid.rebuild(points);
  const auto near_origin = query(grid, {0, 0}, 1.0);
  // Outside any world (and beyond 2^30 cells) or not a number: kept aside, always returned.
  for (std::size_t far : {1u, 2u, 3u, 4u, 5u}) EXPECT_TRUE(std::count(near_origin.begin(), near_origin.end(), far)) << far;
  EXPECT_TRUE(std::count(near_origin.begin(), near_origin.end(), 0u));
  EXPECT_TRUE(std::count(near_origin.begin(), near_origin.end(), 6u));
  EXPECT_FALSE(std::count(near_origin.begin(), near_origin.end(), 7u)) << "500 m away is not in the 3x3 cells";
  // Far from the origin but finite: found where it is.
  const auto there = query(grid, {1e12, 0}, 1.0);
  EXPECT_TRUE(std::count(there.begin(), there.end(), 1u));
  // A query that cannot be placed returns every point.
  EXPECT_EQ(query(grid, {nan, 0}, 1.0).size(), points.size());
  EXPECT_EQ(query(grid, {0, 0}, inf).size(), points.size());
  EXPECT_EQ(query(grid, {0, 0}, nan).size(), points.size());
}

TEST(PlanarGrid, CoincidentPointsAreAllReturned) {
  std::vector<Vector2d> points(5, Vector2d(2.0, -3.0));
  for (int k = 0; k < 30; ++k) points.emplace_back(-100.0 - k, 50.0);  // more points than a query has cells
  PlanarGrid grid(0.3);
  grid.rebuild(points);
  EXPECT_EQ(query(grid, {2.0, -3.0}, 0.0), (std::vector<std::size_t>{0, 1, 2, 3, 4}));
  EXPECT_TRUE(query(grid, {20.0, -3.0}, 0.5).empty());
}

TEST(PlanarGrid, RefusesACellThatIsNotAPositiveNumber) {
  for (double bad : {0.0, -1.0, std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN()})
    EXPECT_THROW(PlanarGrid{bad}, std::invalid_argument) << bad;
}

TEST(MinPairDistance, EqualsTheAllPairsMinimumBitForBit) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 300; ++trial) {
    const double half = std::uniform_real_distribution<double>(0.01, 500.0)(rng);
    std::uniform_real_distribution<double> coordinate(-half, half);
    std::vector<Vector3d> points(static_cast<std::size_t>(std::uniform_int_distribution<int>(0, 120)(rng)));
    const int layout = trial % 4;  // spread, a row along y, a vertical stack, clustered with coincident points
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (layout == 0) points[i] = {coordinate(rng), coordinate(rng), coordinate(rng)};
      if (layout == 1) points[i] = {3.0, coordinate(rng), 1.0};
      if (layout == 2) points[i] = {0.0, 0.0, coordinate(rng)};
      if (layout == 3) points[i] = i % 3 == 0 && i > 0 ? points[i - 1] : Vector3d(coordinate(rng) * 0.01, coordinate(rng), 1.0);
    }
    EXPECT_EQ(min_pair_distance(points), brute_min_pair(points)) << "trial " << trial << ", layout " << layout;
  }
}

TEST(MinPairDistance, IgnoresNonFiniteDistancesAsTheAllPairsMinimumDoes) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(min_pair_distance({}), std::numeric_limits<double>::infinity());
  EXPECT_EQ(min_pair_distance({{1, 2, 3}}), std::numeric_limits<double>::infinity());
  const std::vector<Vector3d> with_nan{{0, 0, 1}, {nan, 0, 1}, {4, 0, 1}, {0, 1e301, 1}, {7, 0, 1}};
  EXPECT_EQ(min_pair_distance(with_nan), brute_min_pair(with_nan));
  EXPECT_EQ(min_pair_distance(with_nan), 3.0);
  const std::vector<Vector3d> only_nan{{nan, 0, 0}, {0, nan, 0}};
  EXPECT_EQ(min_pair_distance(only_nan), brute_min_pair(only_nan));
}

}  // namespace
}  // namespace swarm
