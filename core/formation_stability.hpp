#pragma once
// Linear stability of the formation flown through the nested-saturation
// position loop (docs/formation_stability.md). Pure; used by the tests and the
// docs' tables, and by anyone choosing gains for a new formation.
//
// Near a formation's equilibrium the force of eq. (26) is F = -S dxi, with S
// the stiffness matrix (the Hessian of the total potential: K_ij u u^T per
// edge, u the unit vector along it, plus the goal terms, plus the bending
// term of core/formation_bending.hpp). Its eigenvectors decouple the swarm into modes; the mode with eigenvalue
// lambda has, with the linearised loop of eqs. (45)-(50) (poles -k1..-k4 for
// a single vehicle, lambda = 1), the characteristic polynomial
//     s^4 + e1 s^3 + e2 s^2 + e3 s + lambda e4,
// e_m the elementary symmetric polynomials of k1..k4. Routh-Hurwitz: stable
// for 0 < lambda < e3 (e1 e2 - e3) / (e1^2 e4) (critical_stiffness).
#include <map>

#include <Eigen/Core>

#include "core/formation.hpp"
#include "core/nested_saturation.hpp"

namespace swarm {

// lambda_crit above: 6.106 for Table I's k1..k4. The bounds b1..b4 do not
// enter (they are inactive near the equilibrium); K and b enter through S.
double critical_stiffness(const NestedSaturationParams& position);

// S at a layout of the formation (planar positions of every member, e.g. the
// shape's points), with the pair gains normalised as `normalisation` says and
// the goal terms of eqs. (20)-(22) for the leader (isotropic, K) and every
// follower bound to it (K along the line to the leader), the leader at the goal,
// and the bending term of every straight triple (core/formation_bending.hpp):
// K_t a a^T across the row, a = (1, -(1 - lambda), -lambda) on (m, j, k).
Eigen::MatrixXd formation_stiffness(const Formation& formation, const std::map<VehicleId, Vec2>& layout,
                                    GainNormalisation normalisation, const BendingParams& bending = {});

// Largest real part of the eigenvalues of formation_stiffness. Without
// straight triples S is symmetric and this is its largest eigenvalue; the
// bending term makes it non-symmetric (the leader takes no share), so its
// eigenvalues may be complex: see max_pole_real_part.
double max_stiffness(const Formation& formation, const std::map<VehicleId, Vec2>& layout,
                     GainNormalisation normalisation, const BendingParams& bending = {});

// The exact test for any S: for every eigenvalue lambda of S (complex in
// general, the free rotation's zero left out) the roots of
// s^4 + e1 s^3 + e2 s^2 + e3 s + lambda e4, found as the eigenvalues of its
// companion matrix. Returns the largest real part over all of them: < 0
// means every mode is linearly stable (for real lambda exactly
// 0 < lambda < critical_stiffness).
double max_pole_real_part(const Formation& formation, const std::map<VehicleId, Vec2>& layout,
                          GainNormalisation normalisation, const BendingParams& bending,
                          const NestedSaturationParams& position);

}  // namespace swarm
