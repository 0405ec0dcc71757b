// Planar realisability (core/formation_realisability.hpp) on distance sets
// whose (non-)realisability in the plane is known from first principles: the
// generated shapes (points in the plane by construction), flexible but
// consistent sets, triangle-inequality violations and the regular tetrahedron.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/formation.hpp"
#include "core/formation_realisability.hpp"
#include "core/formation_shapes.hpp"
#include "tests/unit/shape_test_support.hpp"

namespace swarm {
namespace {

using Density = ShapeOptions::Density;

using shape_test::from_distances;
using shape_test::ids;
using shape_test::kCounts;
using shape_test::min_count;


TEST(ShapeRealisability, EveryGeneratedShapeIsRealisable) {
  for (const auto& shape : shape_names())
    for (std::size_t n : kCounts) {
      if (n < min_count(shape)) continue;
      for (Density d : {Density::kDense, Density::kSparse}) {
        SCOPED_TRACE(shape + " n=" + std::to_string(n) + (d == Density::kDense ? " dense" : " sparse"));
        const auto report = check_planar_realisability(make_shape(shape, ids(n), 1, {2.0, d}));
        EXPECT_TRUE(report.realisable) << report.problem;
        EXPECT_LT(report.residual, 1e-6);
        EXPECT_TRUE(report.problem.empty());
      }
    }
}

TEST(ShapeRealisability, FlexibleButConsistentSetsAreRealisable) {
  // A 4-cycle of 2 m sides: any rhombus meets it.
  const auto report = check_planar_realisability(
      from_distances(ids(4), {{1, 2, 2.0}, {2, 3, 2.0}, {3, 4, 2.0}, {1, 4, 2.0}}));
  EXPECT_TRUE(report.realisable) << report.problem;
  EXPECT_LT(report.residual, 1e-6);
  // No constraints at all.
  EXPECT_TRUE(check_planar_realisability(from_distances(ids(3), {})).realisable);
}

TEST(ShapeRealisability, FourPointsWithOneImpossibleDistanceNameThePair) {
  // Square of side 2 (diagonals 2 sqrt 2), but 1-4 (a side) asked to be 5 m:
  // longer than 1-2 + 2-4 = 2 + 2.83 m, impossible in any dimension.
  const double diagonal = 2.0 * std::sqrt(2.0);
  const auto report = check_planar_realisability(from_distances(
      ids(4), {{1, 2, 2.0}, {2, 3, 2.0}, {3, 4, 2.0}, {1, 4, 5.0}, {1, 3, diagonal}, {2, 4, diagonal}}));
  EXPECT_FALSE(report.realisable);
  EXPECT_GT(report.residual, 0.1);
  EXPECT_NE(report.problem.find("distance 1-4 = 5 m"), std::string::npos) << report.problem;
}

TEST(ShapeRealisability, SparseChainWithImpossibleClosingDistanceNamesThePair) {
  // Path 1-2-3-4 has length 6 m; 1-4 = 10 m cannot be met.
  const auto report = check_planar_realisability(
      from_distances(ids(4), {{1, 2, 2.0}, {2, 3, 2.0}, {3, 4, 2.0}, {1, 4, 10.0}}));
  EXPECT_FALSE(report.realisable);
  // The four distance errors e_k must absorb 10 - 6 = 4 m around the cycle:
  // least squares spreads it equally, 1 m each, and no layout does better.
  EXPECT_NEAR(report.residual, 1.0, 1e-4);
  EXPECT_NE(report.problem.find("distance 1-4 = 10 m"), std::string::npos) << report.problem;
  EXPECT_NE(report.problem.find("1-2-3-4"), std::string::npos) << report.problem;
}

TEST(ShapeRealisability, TriangleInequalityViolationIsNotRealisable) {
  const auto report = check_planar_realisability(from_distances(ids(3), {{1, 2, 1.0}, {2, 3, 1.0}, {1, 3, 3.0}}));
  EXPECT_FALSE(report.realisable);
  // Best layout is collinear with legs x, x, 2x: 2(x-1)^2 + (2x-3)^2 is least
  // at x = 4/3, every error is 1/3 m.
  EXPECT_NEAR(report.residual, 1.0 / 3.0, 1e-6);
  EXPECT_NE(report.problem.find("triangle inequality"), std::string::npos) << report.problem;
  EXPECT_NE(report.problem.find("1-3"), std::string::npos) << report.problem;
}

TEST(ShapeRealisability, RegularTetrahedronNeedsThreeDimensions) {
  const double a = 2.0;
  const auto report = check_planar_realisability(
      from_distances(ids(4), {{1, 2, a}, {1, 3, a}, {1, 4, a}, {2, 3, a}, {2, 4, a}, {3, 4, a}}));
  EXPECT_FALSE(report.realisable);
  // A square of side x = a (2 + sqrt 2) / 4 (diagonal x sqrt 2) has squared
  // errors summing to 4(x-a)^2 + 2(x sqrt 2 - a)^2 = 0.1716 a^2, so the best
  // planar layout has an RMS error of at most sqrt(0.1716 / 6) a.
  const double x = a * (2.0 + std::sqrt(2.0)) / 4.0;
  const double square = std::sqrt((4 * std::pow(x - a, 2) + 2 * std::pow(x * std::sqrt(2.0) - a, 2)) / 6.0);
  EXPECT_LE(report.residual, square + 1e-6);
  EXPECT_GT(report.residual, 0.05 * a);
  EXPECT_NE(report.problem.find("3 dimensions"), std::string::npos) << report.problem;
}

TEST(ShapeRealisability, SparseSetContainingATetrahedronIsNotRealisable) {
  // Tetrahedron 1-4 plus vehicle 5 hung from 1 and 2: sparse, so the stress
  // minimisation path decides, and no path inequality fails.
  const double a = 2.0;
  const auto report = check_planar_realisability(from_distances(
      ids(5), {{1, 2, a}, {1, 3, a}, {1, 4, a}, {2, 3, a}, {2, 4, a}, {3, 4, a}, {1, 5, a}, {2, 5, a}}));
  EXPECT_FALSE(report.realisable);
  EXPECT_GT(report.residual, 0.01);
  EXPECT_NE(report.problem.find("cannot be met"), std::string::npos) << report.problem;
}

TEST(ShapeRealisability, ReportsMalformedDistances) {
  EXPECT_FALSE(check_planar_realisability(from_distances(ids(2), {{1, 1, 2.0}})).realisable);
  EXPECT_FALSE(check_planar_realisability(from_distances(ids(2), {{1, 2, -2.0}})).realisable);
  const auto twice = check_planar_realisability(from_distances(ids(2), {{1, 2, 2.0}, {2, 1, 3.0}}));
  EXPECT_FALSE(twice.realisable);
  EXPECT_NE(twice.problem.find("twice"), std::string::npos) << twice.problem;
}

}  // namespace
}  // namespace swarm
