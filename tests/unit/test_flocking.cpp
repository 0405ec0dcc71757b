// Olfati-Saber's flocking (core/flocking.hpp) against the equations of
// "Flocking for multi-agent dynamic systems: algorithms and theory" as
// docs/laws.md writes them: values worked out by hand, each term as minus the
// finite-difference gradient of its potential, the symmetries the paper's
// proofs use (sum of the pair terms is zero), and the beta-agent's geometry.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

#include "core/flocking.hpp"

namespace swarm {
namespace {

const FlockingParams kParams{};  // d = 2 m, kappa = 1.2, eps = 0.1, h = 0.2 / 0.9, a = b = 5

TEST(SigmaNorm, MatchesItsDefinition) {
  // (sqrt(1 + 0.1 * 25) - 1) / 0.1 = (sqrt(3.5) - 1) * 10
  EXPECT_NEAR(sigma_norm(Vec2(3.0, 4.0), 0.1), 8.708286933869706, 1e-12);
  EXPECT_EQ(sigma_norm(Vec2::Zero(), 0.1), 0.0);
  // |z|^2 / 2 for small eps |z|^2 (smooth at 0, unlike |z|), |z| / sqrt(eps) - 1 / eps for large.
  EXPECT_NEAR(sigma_norm(1.0, 1e-8), 0.5, 1e-7);
  EXPECT_NEAR(sigma_norm(1e-4, 0.1), 0.5e-8, 1e-12);
  EXPECT_NEAR(sigma_norm(1e6, 0.1) / (1e6 / std::sqrt(0.1) - 10.0), 1.0, 1e-9);
}

TEST(SigmaNorm, GradientIsFiniteDifference) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coord(-6.0, 6.0);
  for (int trial = 0; trial < 200; ++trial) {
    const Vec2 z(coord(rng), coord(rng));
    const double h = 1e-6;
    const Vec2 fd((sigma_norm(Vec2(z + Vec2(h, 0)), 0.1) - sigma_norm(Vec2(z - Vec2(h, 0)), 0.1)) / (2 * h),
                  (sigma_norm(Vec2(z + Vec2(0, h)), 0.1) - sigma_norm(Vec2(z - Vec2(0, h)), 0.1)) / (2 * h));
    EXPECT_NEAR((sigma_gradient(z, 0.1) - fd).norm(), 0.0, 1e-8) << z.transpose();
    // sigma_eps(z) = z / (1 + eps ||z||_sigma): the paper's second form.
    EXPECT_NEAR((sigma_gradient(z, 0.1) - z / (1 + 0.1 * sigma_norm(z, 0.1))).norm(), 0.0, 1e-12);
  }
}

TEST(Bump, IsOneThenACosineThenZero) {
  const double h = 0.2;
  EXPECT_EQ(bump(0.0, h), 1.0);
  EXPECT_EQ(bump(0.19, h), 1.0);
  EXPECT_DOUBLE_EQ(bump(0.2, h), 1.0);       // cos(0)
  EXPECT_NEAR(bump(0.6, h), 0.5, 1e-15);      // halfway: cos(pi / 2)
  EXPECT_NEAR(bump(1.0, h), 0.0, 1e-15);      // cos(pi)
  EXPECT_EQ(bump(1.01, h), 0.0);
  EXPECT_EQ(bump(-0.1, h), 0.0);
  EXPECT_NEAR(bump(0.7174012859584673, h), 0.277562908280676, 1e-12);  // a_ij of a pair at d (see ConsensusTerm)
  // C1: the slope is 0 at both ends of the cosine (the paper's smooth adjacency).
  const double s = 1e-5;
  EXPECT_NEAR((bump(h + s, h) - bump(h, h)) / s, 0.0, 1e-4);
  EXPECT_NEAR((bump(1.0, h) - bump(1.0 - s, h)) / s, 0.0, 1e-4);
}

TEST(ActionFunction, IsZeroAtZeroAndBoundedByAAndB) {
  for (auto [a, b] : {std::pair{5.0, 5.0}, {2.0, 5.0}, {0.5, 8.0}}) {
    EXPECT_NEAR(action_phi(0.0, a, b), 0.0, 1e-14) << a << " " << b;  // c = |a - b| / sqrt(4ab) makes phi(0) = 0
    EXPECT_NEAR(action_phi(1e6, a, b), a, 1e-6);
    EXPECT_NEAR(action_phi(-1e6, a, b), -b, 1e-6);
    for (double z = -5; z < 5; z += 0.25) EXPECT_LT(action_phi(z, a, b), action_phi(z + 0.25, a, b));
  }
  // a = 2, b = 5, z = 1: c = 3 / sqrt(40); (7 sigma_1(1 + c) - 3) / 2, by hand.
  EXPECT_NEAR(action_phi(1.0, 2.0, 5.0), 1.396572381319109, 1e-12);
}

TEST(PhiAlpha, RepelsBelowDAttractsUpToRAndVanishesBeyond) {
  const double d_alpha = sigma_norm(2.0, 0.1), r_alpha = sigma_norm(2.4, 0.1);
  EXPECT_NEAR(d_alpha, 1.8321595661992318, 1e-12);
  EXPECT_NEAR(r_alpha, 2.553883861180173, 1e-12);
  EXPECT_NEAR(phi_alpha(d_alpha, kParams), 0.0, 1e-12);
  for (double z = 0.01; z < d_alpha - 1e-3; z += 0.05) EXPECT_LT(phi_alpha(z, kParams), 0.0) << z;
  for (double z = d_alpha + 1e-3; z < r_alpha - 1e-3; z += 0.02) EXPECT_GT(phi_alpha(z, kParams), 0.0) << z;
  EXPECT_NEAR(phi_alpha(r_alpha, kParams), 0.0, 1e-12);
  EXPECT_EQ(phi_alpha(r_alpha + 0.1, kParams), 0.0);
  // At z = 0: the bump is 1 and phi(-d_alpha) = 5 sigma_1(-d_alpha), a = b = 5.
  EXPECT_NEAR(phi_alpha(0.0, kParams), 5.0 * -d_alpha / std::sqrt(1 + d_alpha * d_alpha), 1e-12);
}

TEST(PsiAlpha, IsTheIntegralOfPhiAlphaAndMinimalAtTheLattice) {
  const double d_alpha = sigma_norm(2.0, 0.1);
  EXPECT_NEAR(psi_alpha(d_alpha, kParams), 0.0, 1e-15);
  for (double z = 0.2; z < 3.0; z += 0.1) {
    const double h = 1e-5;
    EXPECT_NEAR((psi_alpha(z + h, kParams) - psi_alpha(z - h, kParams)) / (2 * h), phi_alpha(z, kParams), 1e-6) << z;
    EXPECT_GE(psi_alpha(z, kParams), 0.0);
  }
}

std::vector<FlockingNeighbour> others(const std::vector<Vec2>& q, std::size_t i, const std::vector<Vec2>& p = {}) {
  std::vector<FlockingNeighbour> out;
  for (std::size_t j = 0; j < q.size(); ++j)
    if (j != i) out.push_back({q[j], p.empty() ? Vec2::Zero() : p[j], true});
  return out;
}

TEST(GradientTerm, IsMinusTheGradientOfTheLatticeEnergy) {
  FlockingParams p = kParams;
  p.c1_alpha = 1.0;  // algorithm 2's unit gain: u_alpha = -grad V
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> coord(-2.0, 2.0);
  int checked = 0;
  for (int trial = 0; trial < 40; ++trial) {
    std::vector<Vec2> q;
    for (int k = 0; k < 5; ++k) q.emplace_back(coord(rng), coord(rng));
    for (std::size_t i = 0; i < q.size(); ++i) {
      const FlockingAcceleration u = flocking_acceleration(q[i], Vec2::Zero(), others(q, i), std::nullopt, {}, p);
      Vec2 fd;
      for (int axis = 0; axis < 2; ++axis) {
        const double h = 1e-5;
        std::vector<Vec2> plus = q, minus = q;
        plus[i][axis] += h;
        minus[i][axis] -= h;
        fd[axis] = -(lattice_energy(plus, p) - lattice_energy(minus, p)) / (2 * h);
      }
      EXPECT_NEAR((u.gradient - fd).norm(), 0.0, 1e-5 * (1 + fd.norm())) << "trial " << trial << " agent " << i;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 200);
}

TEST(GradientTerm, PairTermsCancelAndAnAlphaLatticeHasZeroEnergy) {
  // An equilateral triangle of side d: every pair at d, V = 0 and no force.
  const double d = kParams.lattice_distance;
  const std::vector<Vec2> lattice{{0, 0}, {d, 0}, {d / 2, d * std::sqrt(3.0) / 2}};
  EXPECT_NEAR(lattice_energy(lattice, kParams), 0.0, 1e-12);
  for (std::size_t i = 0; i < 3; ++i)
    EXPECT_NEAR(flocking_acceleration(lattice[i], Vec2::Zero(), others(lattice, i), std::nullopt, {}, kParams).gradient.norm(),
                0.0, 1e-12);
  // Any configuration: the gradient and consensus terms sum to zero over the
  // flock (phi_alpha and a_ij are symmetric, n_ij = -n_ji): momentum is kept.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> coord(-2.0, 2.0);
  std::vector<Vec2> q, v;
  for (int k = 0; k < 6; ++k) q.emplace_back(coord(rng), coord(rng)), v.emplace_back(coord(rng), coord(rng));
  Vec2 gradient = Vec2::Zero(), consensus = Vec2::Zero();
  for (std::size_t i = 0; i < q.size(); ++i) {
    const auto u = flocking_acceleration(q[i], v[i], others(q, i, v), std::nullopt, {}, kParams);
    gradient += u.gradient;
    consensus += u.consensus;
  }
  EXPECT_NEAR(gradient.norm(), 0.0, 1e-12);
  EXPECT_NEAR(consensus.norm(), 0.0, 1e-12);
  EXPECT_GT(lattice_energy(q, kParams), 0.0);
}

TEST(ConsensusTerm, IsAijTimesTheVelocityDifferenceWithinRangeOnly) {
  // Two agents at d: a_ij = rho_0.2(||d||_sigma / ||r||_sigma) = 0.27756 (by hand, see Bump).
  const std::vector<FlockingNeighbour> j{{Vec2(2.0, 0.0), Vec2(0.0, 1.0), true}};
  const auto u = flocking_acceleration(Vec2::Zero(), Vec2(1.0, 0.0), j, std::nullopt, {}, kParams);
  EXPECT_NEAR((u.consensus - kParams.c2_alpha * 0.277562908280676 * Vec2(-1.0, 1.0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(u.gradient.norm(), 0.0, 1e-12);  // at d
  // Beyond r = 2.4 m: not a neighbour.
  const std::vector<FlockingNeighbour> far{{Vec2(2.41, 0.0), Vec2(0.0, 1.0), true}};
  EXPECT_EQ(flocking_acceleration(Vec2::Zero(), Vec2(1.0, 0.0), far, std::nullopt, {}, kParams).total, Vec2::Zero());
  // A lost (non-cooperative) neighbour is only avoided: no consensus, no attraction.
  const std::vector<FlockingNeighbour> lost_far{{Vec2(2.2, 0.0), Vec2(0.0, 1.0), false}};
  EXPECT_EQ(flocking_acceleration(Vec2::Zero(), Vec2::Zero(), lost_far, std::nullopt, {}, kParams).total, Vec2::Zero());
  const std::vector<FlockingNeighbour> lost_near{{Vec2(1.0, 0.0), Vec2(0.0, 1.0), false}};
  const auto pushed = flocking_acceleration(Vec2::Zero(), Vec2::Zero(), lost_near, std::nullopt, {}, kParams);
  EXPECT_LT(pushed.gradient.x(), 0.0);
  EXPECT_EQ(pushed.consensus, Vec2::Zero());
}

TEST(NavigationTerm, IsBoundedSigma1PositionFeedbackWithDamping) {
  const Vec2 goal(10.0, 0.0), q(0.0, 0.0), p(0.5, 0.0);
  const auto u = flocking_acceleration(q, p, {}, goal, {}, kParams);
  // -c1 (q - q_r) / sqrt(1 + |q - q_r|^2) - c2 p = c1 * 10 / sqrt(101) - c2 * 0.5 in x.
  EXPECT_NEAR(u.navigation.x(), kParams.c1_gamma * 10.0 / std::sqrt(101.0) - kParams.c2_gamma * 0.5, 1e-12);
  EXPECT_NEAR(u.navigation.y(), 0.0, 1e-15);
  EXPECT_LE(flocking_acceleration(q, Vec2::Zero(), {}, Vec2(1e6, 0), {}, kParams).navigation.norm(), kParams.c1_gamma);
  EXPECT_EQ(flocking_acceleration(q, p, {}, std::nullopt, {}, kParams).navigation, Vec2::Zero());  // no goal
}

TEST(BetaAgent, IsTheNearestBorderPointWithTheTangentialVelocity) {
  const Obstacle o{1, Vec2(0.0, 0.0), 1.0};
  const BetaAgent b = beta_agent(Vec2(3.0, 0.0), Vec2(1.0, 1.0), o);
  EXPECT_NEAR((b.position - Vec2(1.0, 0.0)).norm(), 0.0, 1e-15);   // mu q + (1 - mu) y, mu = 1/3
  EXPECT_NEAR((b.velocity - Vec2(0.0, 1.0 / 3.0)).norm(), 0.0, 1e-15);  // mu (I - a a^T) p, a = (1, 0)
}

TEST(ObstacleTerm, PushesAwayWithinDPrimeAndIsMinusAGradientAtRest) {
  const Obstacle o{1, Vec2(0.0, 0.0), 1.0};
  // d' = 0.6 d = 1.2 m of clearance: at 0.5 m clearance it pushes out, at 1.3 m nothing.
  const auto near = flocking_acceleration(Vec2(1.5, 0.0), Vec2::Zero(), {}, std::nullopt, {o}, kParams);
  EXPECT_GT(near.obstacle.x(), 0.0);
  EXPECT_NEAR(near.obstacle.y(), 0.0, 1e-15);
  EXPECT_EQ(flocking_acceleration(Vec2(2.3, 0.0), Vec2::Zero(), {}, std::nullopt, {o}, kParams).obstacle, Vec2::Zero());
  // At rest the beta term is c1_beta phi_beta(||q^ - q||_sigma) n^: minus the gradient in q of
  // c1_beta psi_beta(clearance), psi_beta(s) = integral of phi_beta(||.||_sigma) d||.||_sigma.
  auto potential = [&](const Vec2& q) {
    const double z_end = sigma_norm(q.norm() - 1.0, kParams.sigma_epsilon), d_beta = sigma_norm(1.2, kParams.sigma_epsilon);
    double sum = 0;
    const int n = 4000;
    for (int k = 0; k < n; ++k) sum += phi_beta(z_end + (d_beta - z_end) * (k + 0.5) / n, kParams);
    return -kParams.c1_beta * sum * (d_beta - z_end) / n;  // -c1 * integral from z to d_beta
  };
  for (const Vec2& q : {Vec2(1.4, 0.3), Vec2(-1.2, 1.1), Vec2(0.2, -1.9)}) {
    const double h = 1e-5;
    const Vec2 fd(-(potential(q + Vec2(h, 0)) - potential(q - Vec2(h, 0))) / (2 * h),
                  -(potential(q + Vec2(0, h)) - potential(q - Vec2(0, h))) / (2 * h));
    const auto u = flocking_acceleration(q, Vec2::Zero(), {}, std::nullopt, {o}, kParams);
    EXPECT_NEAR((u.obstacle - fd).norm(), 0.0, 1e-4 * (1 + fd.norm())) << q.transpose();
  }
}

TEST(Validation, NamesTheFirstBadParameter) {
  EXPECT_TRUE(validate_flocking(kParams).empty());
  FlockingParams p = kParams;
  p.phi_a = 6;  // a > b: phi(0) != 0
  ASSERT_FALSE(validate_flocking(p).empty());
  EXPECT_EQ(validate_flocking(p).front().rfind("phi_a", 0), 0u);
  p = kParams;
  p.bump_alpha = 1.0;
  EXPECT_EQ(validate_flocking(p).front().rfind("bump_alpha", 0), 0u);
  p = kParams;
  p.range_ratio = 1.0;
  EXPECT_EQ(validate_flocking(p).front().rfind("range_ratio", 0), 0u);
}

}  // namespace
}  // namespace swarm
