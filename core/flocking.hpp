#pragma once
// Olfati-Saber's flocking for double integrators q_i'' = u_i: the alpha-lattice
// gradient term, velocity consensus, obstacle avoidance by beta-agents and the
// navigational feedback (gamma) term. R. Olfati-Saber, "Flocking for
// multi-agent dynamic systems: algorithms and theory", IEEE Transactions on
// Automatic Control 51(3), 2006. docs/laws.md writes out every equation used
// here, in this file's names, and says where this code departs from the paper.
// Pure, planar (the altitude is held by eq. (27) of the formation paper).
#include <optional>
#include <string>
#include <vector>

#include "core/potential_field.hpp"

namespace swarm {

struct FlockingParams {
  double lattice_distance = 2.0;   // d, m: the alpha-lattice's side
  double range_ratio = 1.2;        // kappa = r / d: interaction range r over d
  double sigma_epsilon = 0.1;      // epsilon of the sigma-norm, 1/m (||z||_sigma is in m)
  double bump_alpha = 0.2;         // h of rho_h in phi_alpha and a_ij, in (0, 1)
  double bump_beta = 0.9;          // h of rho_h in phi_beta and b_ik, in (0, 1)
  double phi_a = 5.0;              // a of phi: bound of the attraction, 0 < a <= b
  double phi_b = 5.0;              // b of phi: bound of the repulsion
  double c1_alpha = 0.3;           // gradient term gain
  double c2_alpha = 0.6;           // velocity consensus gain, 1/s
  double c1_beta = 1.5;            // obstacle gradient gain
  double c2_beta = 1.0;            // obstacle velocity gain, 1/s
  double c1_gamma = 0.4;           // navigational feedback: position gain (bounded by sigma_1), m/s^2
  double c2_gamma = 0.2;           // navigational feedback: velocity gain, 1/s
  double obstacle_distance_ratio = 0.6;  // d' / d: wanted clearance to an obstacle's border over d
  // F_i = this * u_i: the acceleration u_i (m/s^2) as the formation paper's
  // displacement F_i (m) that the nested saturation of eqs. (49), (57) flies.
  double displacement_per_acceleration = 1.0;  // s^2
};

// sigma-norm ||z||_sigma = (sqrt(1 + eps |z|^2) - 1) / eps (differentiable at 0).
double sigma_norm(const Vec2& z, double epsilon);
double sigma_norm(double distance, double epsilon);  // of any z with |z| = distance
// Its gradient sigma_eps(z) = z / sqrt(1 + eps |z|^2) = z / (1 + eps ||z||_sigma).
Vec2 sigma_gradient(const Vec2& z, double epsilon);
// sigma_1(z) = z / sqrt(1 + z^2), and the vector form z / sqrt(1 + |z|^2).
double sigma_1(double z);
Vec2 sigma_1(const Vec2& z);
// Bump function rho_h: 1 on [0, h), (1 + cos(pi (z - h) / (1 - h))) / 2 on
// [h, 1], 0 beyond (and for z < 0).
double bump(double z, double h);
// phi(z) = ((a + b) sigma_1(z + c) + (a - b)) / 2, c = |a - b| / sqrt(4 a b): phi(0) = 0,
// phi -> a as z -> inf (attraction), -> -b as z -> -inf (repulsion).
double action_phi(double z, double a, double b);
// phi_alpha(z) = rho_h(z / r_alpha) phi(z - d_alpha), z a sigma-norm, r_alpha = ||r||_sigma,
// d_alpha = ||d||_sigma.
double phi_alpha(double z, const FlockingParams& p);
// psi_alpha(z) = integral of phi_alpha from d_alpha to z: the pair potential,
// >= 0 and 0 only at z = d_alpha (by quadrature: no closed form with the bump).
double psi_alpha(double z, const FlockingParams& p);
// phi_beta(z) = rho_h(z / d_beta) (sigma_1(z - d_beta) - 1), d_beta = ||d'||_sigma.
double phi_beta(double z, const FlockingParams& p);

// V(q) = 1/2 sum_i sum_{j != i} psi_alpha(||q_j - q_i||_sigma): the lattice
// energy, 0 exactly for an alpha-lattice; its negative gradient in q_i is the
// gradient term of u_i (c1_alpha = 1).
double lattice_energy(const std::vector<Vec2>& positions, const FlockingParams& p);

struct FlockingNeighbour {
  Vec2 position = Vec2::Zero();  // m
  Vec2 velocity = Vec2::Zero();  // m/s
  // false: its agent is lost (vehicle in failsafe): only the repulsive part
  // of the gradient term, no attraction and no consensus.
  bool cooperative = true;
};

struct FlockingAcceleration {
  Vec2 gradient = Vec2::Zero();    // c1_alpha sum phi_alpha(||q_ij||_sigma) n_ij, m/s^2
  Vec2 consensus = Vec2::Zero();   // c2_alpha sum a_ij (p_j - p_i)
  Vec2 obstacle = Vec2::Zero();    // beta-agents: c1_beta sum phi_beta n_ik + c2_beta sum b_ik (p^_k - p_i)
  Vec2 navigation = Vec2::Zero();  // -c1_gamma sigma_1(q_i - q_r) - c2_gamma p_i (static goal: p_r = 0)
  Vec2 total = Vec2::Zero();       // u_i
};

// u_i for agent i at q (m), p (m/s). Neighbours beyond r contribute nothing;
// an obstacle contributes while its beta-agent is within d'. `goal` empty: no
// navigational term (free flocking).
FlockingAcceleration flocking_acceleration(const Vec2& q, const Vec2& p, const std::vector<FlockingNeighbour>& neighbours,
                                           const std::optional<Vec2>& goal, const std::vector<Obstacle>& obstacles,
                                           const FlockingParams& params);

// The beta-agent of a circular obstacle seen from q (q outside it): the
// nearest point of its border, and the velocity p projected on the border's
// tangent and scaled by mu = R / |q - y_k|.
struct BetaAgent {
  Vec2 position = Vec2::Zero();
  Vec2 velocity = Vec2::Zero();
};
BetaAgent beta_agent(const Vec2& q, const Vec2& p, const Obstacle& obstacle);

// Every parameter in range, else the first problem as one line naming the key.
std::vector<std::string> validate_flocking(const FlockingParams& p);

}  // namespace swarm
