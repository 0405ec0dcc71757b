#include "core/formation_stability.hpp"

#include <Eigen/Eigenvalues>

#include <complex>
#include <limits>

namespace swarm {
namespace {

// The linearised position loop's characteristic polynomial without the
// formation: prod (s + k_i) = s^4 + e1 s^3 + e2 s^2 + e3 s + e4 (elementary
// symmetric polynomials of k1..k4).
struct LoopPolynomial {
  double e1 = 0, e2 = 0, e3 = 0, e4 = 1;
};

LoopPolynomial loop_polynomial(const NestedSaturationParams& position) {
  const auto& k = position.gains;
  LoopPolynomial p;
  for (int i = 0; i < 4; ++i) {
    p.e1 += k[i];
    p.e4 *= k[i];
    for (int j = i + 1; j < 4; ++j) {
      p.e2 += k[i] * k[j];
      for (int l = j + 1; l < 4; ++l) p.e3 += k[i] * k[j] * k[l];
    }
  }
  return p;
}

}  // namespace

double critical_stiffness(const NestedSaturationParams& position) {
  const auto [e1, e2, e3, e4] = loop_polynomial(position);
  return e3 * (e1 * e2 - e3) / (e1 * e1 * e4);
}

Eigen::MatrixXd formation_stiffness(const Formation& f, const std::map<VehicleId, Vec2>& layout,
                                    GainNormalisation normalisation, const BendingParams& bending) {
  std::map<VehicleId, Eigen::Index> index;
  for (const auto& [id, p] : layout) index.emplace(id, static_cast<Eigen::Index>(index.size()));
  const Eigen::Index n = static_cast<Eigen::Index>(index.size());
  Eigen::MatrixXd s = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  std::map<VehicleId, std::size_t> degree;
  for (const auto& e : f.edges) {
    ++degree[e.id_i];
    ++degree[e.id_j];
  }
  auto add_block = [&s](Eigen::Index r, Eigen::Index c, const Eigen::Matrix2d& b) { s.block<2, 2>(2 * r, 2 * c) += b; };
  for (const auto& e : f.edges) {
    const Eigen::Index i = index.at(e.id_i), j = index.at(e.id_j);
    const Vec2 u = (layout.at(e.id_i) - layout.at(e.id_j)).normalized();
    // Hessian of eq. (17) at L = L_d: K_ij along the edge, zero across it.
    const Eigen::Matrix2d b = normalised_pair_gain(f.gains.k, degree[e.id_i], degree[e.id_j], normalisation) * u * u.transpose();
    add_block(i, i, b);
    add_block(j, j, b);
    add_block(i, j, -b);
    add_block(j, i, -b);
  }
  for (const BendingTriple& t : straight_triples(f, bending)) {
    // Hessian of V_t at e_t = 0: K_t a_r a_s (I - u u^T) for the vehicles r, s of the triple.
    const Vec2 u = (layout.at(t.k) - layout.at(t.j)).normalized();
    const Eigen::Matrix2d across = Eigen::Matrix2d::Identity() - u * u.transpose();
    const std::pair<VehicleId, double> a[3] = {{t.m, 1.0}, {t.j, -(1.0 - t.lambda)}, {t.k, -t.lambda}};
    for (const auto& [r, ar] : a)
      if (r != f.leader)  // the leader takes no share (core/formation_bending.hpp)
        for (const auto& [q, aq] : a) add_block(index.at(r), index.at(q), t.k_gain * ar * aq * across);
  }
  const Vec2 goal = layout.at(f.leader);
  for (const auto& [id, i] : index) {
    const LocalFormation local = local_formation(f, id, normalisation);
    if (!local.goal_distance) continue;
    if (*local.goal_distance == 0.0) {
      add_block(i, i, f.gains.k * Eigen::Matrix2d::Identity());  // eq. (17) about its minimum at the goal
    } else {
      const Vec2 u = (layout.at(id) - goal).normalized();
      add_block(i, i, f.gains.k * u * u.transpose());
    }
  }
  return s;
}

double max_stiffness(const Formation& f, const std::map<VehicleId, Vec2>& layout, GainNormalisation normalisation,
                     const BendingParams& bending) {
  const Eigen::EigenSolver<Eigen::MatrixXd> solver(formation_stiffness(f, layout, normalisation, bending), false);
  return solver.eigenvalues().real().maxCoeff();
}

double max_pole_real_part(const Formation& f, const std::map<VehicleId, Vec2>& layout, GainNormalisation normalisation,
                          const BendingParams& bending, const NestedSaturationParams& position) {
  const auto [e1, e2, e3, e4] = loop_polynomial(position);
  const Eigen::EigenSolver<Eigen::MatrixXd> modes(formation_stiffness(f, layout, normalisation, bending), false);
  double worst = -std::numeric_limits<double>::infinity();
  for (Eigen::Index m = 0; m < modes.eigenvalues().size(); ++m) {
    const std::complex<double> lambda = modes.eigenvalues()(m);
    if (std::abs(lambda) < 1e-9) continue;  // the free rotation about the goal
    // Companion matrix of s^4 + e1 s^3 + e2 s^2 + e3 s + lambda e4.
    Eigen::Matrix4cd c = Eigen::Matrix4cd::Zero();
    c(0, 0) = -e1;
    c(0, 1) = -e2;
    c(0, 2) = -e3;
    c(0, 3) = -lambda * e4;
    c(1, 0) = c(2, 1) = c(3, 2) = 1.0;
    const Eigen::ComplexEigenSolver<Eigen::Matrix4cd> poles(c, false);
    worst = std::max(worst, poles.eigenvalues().real().maxCoeff());
  }
  return worst;
}

}  // namespace swarm
