// The bending term across straight rows (core/formation_bending.hpp),
// checked against geometry, finite differences and the flown dynamics.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include <Eigen/Eigenvalues>

#include "core/formation_bending.hpp"
#include "core/formation_controller.hpp"
#include "core/formation_shapes.hpp"
#include "core/formation_stability.hpp"

namespace swarm {
namespace {

std::vector<VehicleId> ids(std::size_t n) {
  std::vector<VehicleId> v(n);
  std::iota(v.begin(), v.end(), 1);
  return v;
}

// Three vehicles on a row: j = 1 at 0, m = 2 at 1.5, k = 3 at 4 (m is 1.5 m from j).
Formation row_of_three() {
  Formation f;
  f.members = {1, 2, 3};
  f.leader = 1;
  f.edges = {{1, 2, 1.5}, {2, 3, 2.5}, {1, 3, 4.0}};
  return f;
}

TEST(FormationBending, FindsTheVehicleBetweenTheOtherTwoOfAStraightTriple) {
  const auto t = straight_triples(row_of_three(), {});
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0].m, 2u);
  EXPECT_EQ(t[0].j, 1u);
  EXPECT_EQ(t[0].k, 3u);
  EXPECT_DOUBLE_EQ(t[0].lambda, 1.5 / 4.0);
}

TEST(FormationBending, ThePapersDeltaAndARingHaveNoStraightTriple) {
  Eigen::MatrixXd d(3, 3);
  d << 0, 2, 2, 2, 0, 2, 2, 2, 0;  // eq. (58)
  EXPECT_TRUE(straight_triples(formation_from_matrix({1, 2, 3}, 1, d), {}).empty());
  // A regular 100-gon's corners bend by 3.6 degrees: not straight.
  EXPECT_TRUE(straight_triples(make_shape("ring", ids(100), 1, {2.0, ShapeOptions::Density::kDense}), {}).empty());
  // Switched off: none anywhere.
  BendingParams off;
  off.enabled = false;
  EXPECT_TRUE(straight_triples(make_shape("line", ids(10), 1, {2.0, ShapeOptions::Density::kDense}), off).empty());
}

TEST(FormationBending, TheForcesOfATripleAreZeroOnTheRowPointTowardItAndSumToZero) {
  const BendingTriple t = straight_triples(row_of_three(), {}).at(0);
  const Vec2 j(0, 0), k(4, 0);
  // On the row (anywhere along it): zero, for all three.
  for (VehicleId self : {1u, 2u, 3u}) {
    EXPECT_EQ(bending_force(self, t, Vec2(1.5, 0), j, k, 3.0), Vec2::Zero());
    EXPECT_EQ(bending_force(self, t, Vec2(2.2, 0), j, k, 3.0), Vec2::Zero());
  }
  // m 0.4 m off the row, and 0.3 m along it from its place.
  const Vec2 m(1.8, 0.4);
  const Vec2 fm = bending_force(2, t, m, j, k, 3.0), fj = bending_force(1, t, m, j, k, 3.0),
             fk = bending_force(3, t, m, j, k, 3.0);
  EXPECT_NEAR(fm.x(), 0.0, 1e-15) << "across the row only";
  EXPECT_LT(fm.y(), 0.0) << "m is pulled back to the row";
  EXPECT_GT(fj.y(), 0.0);
  EXPECT_GT(fk.y(), 0.0);
  EXPECT_LT((fm + fj + fk).norm(), 1e-15) << "no net force on the swarm";
  EXPECT_NEAR(fj.y() / fk.y(), (1 - t.lambda) / t.lambda, 1e-12) << "shared as the lever arms say";
  // Small offsets: linear with the gain K_t (tanh(x/b) b = x).
  const Vec2 small(1.5, 1e-4);
  EXPECT_NEAR(bending_force(2, t, small, j, k, 3.0).y(), -t.k_gain * 1e-4, 1e-12);
}

TEST(FormationBending, TheForceIsBoundedByTheTripleGainTimesB) {
  const BendingTriple t = straight_triples(row_of_three(), {}).at(0);
  for (double y : {1.0, 10.0, 1e3, 1e9}) {
    const Vec2 f = bending_force(2, t, Vec2(1.5, y), Vec2(0, 0), Vec2(4, 0), 3.0);
    EXPECT_LE(f.norm(), t.k_gain * 3.0 * (1 + 1e-12));
    EXPECT_TRUE(f.allFinite());
  }
  // j and k on the same point: no row, no force.
  EXPECT_EQ(bending_force(2, t, Vec2(1, 1), Vec2(2, 2), Vec2(2, 2), 3.0), Vec2::Zero());
}

// V_t = K_t b^2 ln cosh(|e_t| / b) with the row's direction held fixed.
double frozen_potential(const BendingTriple& t, const Vec2& m, const Vec2& j, const Vec2& k, const Vec2& u, double b) {
  const Vec2 e = m - (1 - t.lambda) * j - t.lambda * k;
  const Vec2 across = e - e.dot(u) * u;
  return t.k_gain * b * b * std::log(std::cosh(across.norm() / b));
}

TEST(FormationBending, TheWeightIsOneOnTheShapeAndFadesOutAsTheRowIsFarFromItsLength) {
  EXPECT_EQ(bending_weight(4.0, 4.0, 0.25), 1.0);
  EXPECT_DOUBLE_EQ(bending_weight(3.5, 4.0, 0.25), 0.5);
  EXPECT_DOUBLE_EQ(bending_weight(4.5, 4.0, 0.25), 0.5);
  EXPECT_EQ(bending_weight(2.0, 4.0, 0.25), 0.0) << "a row folded to half its length";
  EXPECT_EQ(bending_weight(9.0, 4.0, 0.25), 0.0);
  // It scales the force: at d_jk = L_jk (1 - trust / 2) the force is half.
  const BendingTriple t = straight_triples(row_of_three(), {}).at(0);
  const Vec2 full = bending_force(2, t, Vec2(1.5, 0.1), Vec2(0, 0), Vec2(4, 0), 0.5);
  const Vec2 half = bending_force(2, t, Vec2(1.5 * 3.5 / 4, 0.1), Vec2(0, 0), Vec2(3.5, 0), 0.5);
  EXPECT_NEAR(half.y(), 0.5 * full.y(), 1e-12);
}

TEST(FormationBending, EachShareIsMinusTheGradientOfThePotentialByFiniteDifferences) {
  const BendingTriple t = straight_triples(row_of_three(), {}).at(0);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-0.4, 0.4);  // d_jk within 20 % of L_jk: w > 0
  const double b = 0.5, h = 1e-6;
  for (int trial = 0; trial < 50; ++trial) {
    Vec2 p[3] = {Vec2(jitter(rng), jitter(rng)), Vec2(1.5 + jitter(rng), 2 * jitter(rng)),
                 Vec2(4 + jitter(rng), jitter(rng))};  // j, m, k
    const Vec2 u = (p[2] - p[0]).normalized();
    const VehicleId who[3] = {1, 2, 3};
    for (int r = 0; r < 3; ++r) {
      Vec2 grad;
      for (int axis = 0; axis < 2; ++axis) {
        Vec2 plus[3] = {p[0], p[1], p[2]}, minus[3] = {p[0], p[1], p[2]};
        plus[r][axis] += h;
        minus[r][axis] -= h;
        grad[axis] = (frozen_potential(t, plus[1], plus[0], plus[2], u, b) -
                      frozen_potential(t, minus[1], minus[0], minus[2], u, b)) / (2 * h);
      }
      // The weight is held fixed like u (it scales the whole potential).
      const double w = bending_weight((p[2] - p[0]).norm(), t.length, 0.25);
      const Vec2 f = bending_force(who[r], t, p[1], p[0], p[2], b, 0.25);
      EXPECT_NEAR(f.x(), -w * grad.x(), 1e-7) << "trial " << trial << " vehicle " << who[r];
      EXPECT_NEAR(f.y(), -w * grad.y(), 1e-7) << "trial " << trial << " vehicle " << who[r];
    }
  }
}

std::map<VehicleId, Vec2> placed(const Formation& f) {
  std::map<VehicleId, Vec2> at;
  for (std::size_t m = 0; m < f.members.size(); ++m) at[f.members[m]] = f.layout[m];
  return at;
}

// Every vehicle's force of eq. (26) (no goal), bending included, as its own agent computes it.
std::map<VehicleId, ForceBreakdown> forces(const Formation& f, const std::map<VehicleId, Vec2>& at,
                                           const BendingParams& bending) {
  std::vector<Neighbour> all;
  for (const auto& [id, p] : at) all.push_back({id, p, true});
  std::map<VehicleId, ForceBreakdown> out;
  for (const auto& [id, p] : at)
    out[id] = total_force(p, all, local_formation(f, id, GainNormalisation::kDegree, bending), std::nullopt, {}, {});
  return out;
}

TEST(FormationBending, EveryTripleOfTheLibraryIsStraightInTheShapeItself) {
  // Triples found from the edges and those added along their rows: each
  // must have m on the segment j-k of the shape's layout, at lambda, with
  // L_jk the layout's distance.
  for (const std::string& shape : shape_names())
    for (auto density : {ShapeOptions::Density::kDense, ShapeOptions::Density::kSparse})
      for (std::size_t n : {5u, 16u, 30u}) {
        SCOPED_TRACE(shape + " " + std::to_string(n));
        const Formation f = make_shape(shape, ids(n), 1, {2.0, density});
        const auto at = placed(f);
        for (const BendingTriple& t : straight_triples(f, {})) {
          const Vec2 j = at.at(t.j), m = at.at(t.m), k = at.at(t.k);
          EXPECT_NEAR(t.length, (k - j).norm(), 1e-9);
          EXPECT_LT((m - (j + t.lambda * (k - j))).norm(), 1e-9) << t.j << " " << t.m << " " << t.k;
          EXPECT_GT(t.lambda, 0.0);
          EXPECT_LT(t.lambda, 1.0);
        }
      }
}

TEST(FormationBending, ASparseLineGetsTriplesAtEverySpanAlongItsRow) {
  // Its edges reach the second neighbour only; the row gives the rest.
  const Formation f = make_shape("line", ids(17), 1, {2.0, ShapeOptions::Density::kSparse});
  ASSERT_FALSE(desired_distance(f, 1, 17));
  const auto triples = straight_triples(f, {});
  const auto has = [&](VehicleId j, VehicleId m, VehicleId k) {
    return std::any_of(triples.begin(), triples.end(), [&](const BendingTriple& t) {
      return t.m == m && std::minmax(t.j, t.k) == std::minmax(j, k);
    });
  };
  EXPECT_TRUE(has(1, 2, 3));
  EXPECT_TRUE(has(1, 3, 5));
  EXPECT_TRUE(has(1, 5, 9));
  EXPECT_TRUE(has(1, 9, 17));
  EXPECT_TRUE(has(5, 9, 13));
  EXPECT_FALSE(has(1, 4, 7)) << "spans are powers of two";
}

TEST(FormationBending, OnTheExactShapeEveryVehiclesBendingForceIsZero) {
  for (const std::string shape : {"line", "wedge", "grid", "hexagon", "delta"})
    for (auto density : {ShapeOptions::Density::kDense, ShapeOptions::Density::kSparse}) {
      SCOPED_TRACE(shape);
      const Formation f = make_shape(shape, ids(16), 1, {2.0, density});
      const auto at = placed(f);
      for (const auto& [id, fb] : forces(f, at, {})) EXPECT_LT(fb.bending.norm(), 1e-12) << "vehicle " << id;
    }
}

TEST(FormationBending, TheAgentsSharesOfABentLineAddUpToZero) {
  const Formation f = make_shape("line", ids(10), 1, {2.0, ShapeOptions::Density::kDense});
  auto at = placed(f);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0, 0.3);
  for (auto& [id, p] : at) p += Vec2(noise(rng), noise(rng));
  Vec2 sum = Vec2::Zero();
  double largest = 0;
  for (const auto& [id, fb] : forces(f, at, {})) {
    sum += fb.bending;
    largest = std::max(largest, fb.bending.norm());
  }
  const auto all = forces(f, at, {});
  EXPECT_EQ(all.at(f.leader).bending, Vec2::Zero()) << "the leader takes no share";
  // The shares the leader leaves out, from the triples themselves.
  Vec2 leaders = Vec2::Zero();
  for (const BendingTriple& t : local_formation(f, f.leader).bending)
    leaders += bending_force(f.leader, t, at.at(t.m), at.at(t.j), at.at(t.k), 0.5);
  EXPECT_GT(largest, 1e-3);
  EXPECT_GT(leaders.norm(), 1e-3);
  EXPECT_LT((sum + leaders).norm(), 1e-12) << "each triple's three shares, computed by three agents, cancel";
}

// The linearised swarm (docs/formation_stability.md): every mode of a line
// other than the free rotation about the goal has a positive stiffness with
// the term, while without it every mode across the line has none.
std::vector<double> stiffness_eigenvalues(const Formation& f, const BendingParams& bending) {
  const Eigen::EigenSolver<Eigen::MatrixXd> s(formation_stiffness(f, placed(f), GainNormalisation::kDegree, bending), false);
  std::vector<double> re;
  for (Eigen::Index i = 0; i < s.eigenvalues().size(); ++i) re.push_back(s.eigenvalues()(i).real());
  std::sort(re.begin(), re.end());
  return re;
}

TEST(FormationBending, ALineGetsStiffnessAcrossItInEveryBendingMode) {
  BendingParams off;
  off.enabled = false;
  for (auto density : {ShapeOptions::Density::kDense, ShapeOptions::Density::kSparse})
    for (std::size_t n : {3u, 10u, 25u}) {
      SCOPED_TRACE(std::to_string(n));
      const Formation f = make_shape("line", ids(n), 1, {2.0, density});
      const auto without = stiffness_eigenvalues(f, off), with = stiffness_eigenvalues(f, {});
      // Without: the leader's goal term holds it, the distances hold every
      // vehicle along the line, nothing holds the n - 1 followers across it.
      const auto zeros = [](const std::vector<double>& v) {
        return std::count_if(v.begin(), v.end(), [](double x) { return std::abs(x) < 1e-9; });
      };
      EXPECT_EQ(zeros(without), static_cast<std::ptrdiff_t>(n - 1));
      EXPECT_EQ(zeros(with), 1) << "only the rotation about the goal is left free";
      EXPECT_GT(with[1], 0.0);
      std::printf("line %zu %s: smallest nonzero stiffness with the term %.4f (1/s: %.4f)\n", n,
                  density == ShapeOptions::Density::kDense ? "dense" : "sparse", with[1], 0.2377 * with[1]);
    }
}

// max_pole_real_part against the Routh-Hurwitz bound of a symmetric S: the
// paper's delta with K scaled to put its stiffest mode just below and just
// above the critical stiffness.
TEST(FormationBending, ThePoleTestAgreesWithTheCriticalStiffnessForASymmetricFormation) {
  const NestedSaturationParams table_i;
  Eigen::MatrixXd d(3, 3);
  d << 0, 2, 2, 2, 0, 2, 2, 2, 0;
  Formation f = formation_from_matrix({1, 2, 3}, 1, d);
  const std::map<VehicleId, Vec2> at{{1, Vec2(0, 0)}, {2, Vec2(-std::sqrt(3.0), 1)}, {3, Vec2(-std::sqrt(3.0), -1)}};
  const double base = max_stiffness(f, at, GainNormalisation::kNone);
  const PairGains k = f.gains;
  for (double ratio : {0.97, 1.03}) {
    f.gains.k = k.k * ratio * critical_stiffness(table_i) / base;
    const double pole = max_pole_real_part(f, at, GainNormalisation::kNone, {}, table_i);
    if (ratio < 1) EXPECT_LT(pole, 0.0);
    else EXPECT_GT(pole, 0.0);
  }
}

// With the term every shape of the library is still linearly stable with
// Table I's gains (S is no longer symmetric: the leader takes no share).
TEST(FormationBending, EveryShapeOfTheLibraryStaysStableWithTheTerm) {
  const NestedSaturationParams table_i;
  double worst = -1e9;
  std::string worst_case;
  for (const std::string& shape : shape_names())
    for (auto density : {ShapeOptions::Density::kDense, ShapeOptions::Density::kSparse})
      for (std::size_t n : {3u, 4u, 5u, 6u, 7u, 9u, 12u, 16u, 20u, 25u, 30u, 50u, 100u}) {
        if (n < 3 || (density == ShapeOptions::Density::kDense && n > 30)) continue;
        const Formation f = make_shape(shape, ids(n), 1, {2.0, density});
        const double pole = max_pole_real_part(f, placed(f), GainNormalisation::kDegree, {}, table_i);
        if (pole > worst) {
          worst = pole;
          worst_case = shape + " " + std::to_string(n) + (density == ShapeOptions::Density::kDense ? " dense" : " sparse");
        }
        EXPECT_LT(pole, 0.0) << shape << " " << n;
      }
  std::printf("slowest-decaying pole over the library with the bending term: %.4f 1/s (%s)\n", worst, worst_case.c_str());
}

}  // namespace
}  // namespace swarm
