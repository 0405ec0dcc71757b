#include "core/flocking.hpp"

#include <algorithm>
#include <cmath>

namespace swarm {

double sigma_norm(double distance, double epsilon) {
  return (std::sqrt(1.0 + epsilon * distance * distance) - 1.0) / epsilon;
}
double sigma_norm(const Vec2& z, double epsilon) { return sigma_norm(z.norm(), epsilon); }

Vec2 sigma_gradient(const Vec2& z, double epsilon) { return z / std::sqrt(1.0 + epsilon * z.squaredNorm()); }

double sigma_1(double z) { return z / std::sqrt(1.0 + z * z); }
Vec2 sigma_1(const Vec2& z) { return z / std::sqrt(1.0 + z.squaredNorm()); }

double bump(double z, double h) {
  if (z < 0.0 || z > 1.0) return 0.0;
  if (z < h) return 1.0;
  return 0.5 * (1.0 + std::cos(M_PI * (z - h) / (1.0 - h)));
}

double action_phi(double z, double a, double b) {
  const double c = std::abs(a - b) / std::sqrt(4.0 * a * b);
  return 0.5 * ((a + b) * sigma_1(z + c) + (a - b));
}

namespace {
double r_alpha(const FlockingParams& p) { return sigma_norm(p.range_ratio * p.lattice_distance, p.sigma_epsilon); }
double d_alpha(const FlockingParams& p) { return sigma_norm(p.lattice_distance, p.sigma_epsilon); }
double d_beta(const FlockingParams& p) {
  return sigma_norm(p.obstacle_distance_ratio * p.lattice_distance, p.sigma_epsilon);
}
}  // namespace

double phi_alpha(double z, const FlockingParams& p) {
  return bump(z / r_alpha(p), p.bump_alpha) * action_phi(z - d_alpha(p), p.phi_a, p.phi_b);
}

double psi_alpha(double z, const FlockingParams& p) {
  // Composite Simpson over [d_alpha, z]; phi_alpha is C1 (the bump's first
  // derivative is continuous), so 2000 intervals give ~1e-12 relative.
  const double from = d_alpha(p);
  const int n = 2000;
  const double step = (z - from) / n;
  double sum = phi_alpha(from, p) + phi_alpha(z, p);
  for (int k = 1; k < n; ++k) sum += (k % 2 ? 4.0 : 2.0) * phi_alpha(from + k * step, p);
  return sum * step / 3.0;
}

double phi_beta(double z, const FlockingParams& p) {
  const double d = d_beta(p);
  return bump(z / d, p.bump_beta) * (sigma_1(z - d) - 1.0);
}

double lattice_energy(const std::vector<Vec2>& q, const FlockingParams& p) {
  const double range = p.range_ratio * p.lattice_distance;
  double v = 0.0;
  for (std::size_t i = 0; i < q.size(); ++i)
    for (std::size_t j = i + 1; j < q.size(); ++j) {
      const double distance = (q[j] - q[i]).norm();
      // psi_alpha is constant beyond r (phi_alpha = 0 there): integrate to r only.
      v += psi_alpha(sigma_norm(std::min(distance, range), p.sigma_epsilon), p);
    }
  return v;
}

BetaAgent beta_agent(const Vec2& q, const Vec2& p, const Obstacle& obstacle) {
  const Vec2 offset = q - obstacle.center;
  const double distance = offset.norm();
  BetaAgent out;
  if (distance < kCoincidentDistance) {
    out.position = obstacle.center + Vec2(obstacle.radius, 0.0);
    return out;
  }
  const double mu = obstacle.radius / distance;
  const Vec2 a = offset / distance;
  out.position = mu * q + (1.0 - mu) * obstacle.center;
  out.velocity = mu * (p - a * a.dot(p));  // mu P p, P = I - a a^T
  return out;
}

FlockingAcceleration flocking_acceleration(const Vec2& q, const Vec2& p, const std::vector<FlockingNeighbour>& neighbours,
                                           const std::optional<Vec2>& goal, const std::vector<Obstacle>& obstacles,
                                           const FlockingParams& params) {
  FlockingAcceleration out;
  const double eps = params.sigma_epsilon;
  const double range = params.range_ratio * params.lattice_distance;
  const double range_sigma = r_alpha(params);
  for (const FlockingNeighbour& n : neighbours) {
    const Vec2 q_ij = n.position - q;
    const double distance = q_ij.norm();
    if (distance >= range) continue;  // not in N_i (||.||_sigma is increasing: same as z >= r_alpha)
    const double z = sigma_norm(distance, eps);
    double phi = phi_alpha(z, params);
    if (!n.cooperative) phi = std::min(phi, 0.0);  // a lost vehicle is avoided, not followed
    out.gradient += params.c1_alpha * phi * sigma_gradient(q_ij, eps);  // n_ij = sigma_eps(q_j - q_i)
    if (!n.cooperative) continue;
    out.consensus += params.c2_alpha * bump(z / range_sigma, params.bump_alpha) * (n.velocity - p);  // a_ij (p_j - p_i)
  }
  const double beta_range = d_beta(params);
  for (const Obstacle& o : obstacles) {
    const Vec2 offset = q - o.center;
    if (offset.norm() <= o.radius + kCoincidentDistance) {
      // At or inside the border the beta-agent's direction flips (it would
      // pull inward): push straight out at the term's largest magnitude.
      const Vec2 out_dir = offset.norm() > kCoincidentDistance ? Vec2(offset.normalized()) : Vec2(1.0, 0.0);
      out.obstacle -= params.c1_beta * phi_beta(0.0, params) * out_dir;
      continue;
    }
    const BetaAgent beta = beta_agent(q, p, o);
    const Vec2 q_ik = beta.position - q;
    const double z = sigma_norm(q_ik, eps);
    if (z >= beta_range) continue;  // not in N_i^beta: phi_beta and b_ik vanish beyond d_beta
    out.obstacle += params.c1_beta * phi_beta(z, params) * sigma_gradient(q_ik, eps);
    out.obstacle += params.c2_beta * bump(z / beta_range, params.bump_beta) * (beta.velocity - p);
  }
  if (goal) out.navigation = -params.c1_gamma * sigma_1(Vec2(q - *goal)) - params.c2_gamma * p;  // p_r = 0
  out.total = out.gradient + out.consensus + out.obstacle + out.navigation;
  return out;
}

std::vector<std::string> validate_flocking(const FlockingParams& p) {
  std::vector<std::string> problems;
  auto positive = [&](double v, const char* key) {
    if (!(v > 0) || !std::isfinite(v)) problems.push_back(std::string(key) + ": must be > 0");
  };
  positive(p.lattice_distance, "lattice_distance_m");
  positive(p.sigma_epsilon, "sigma_epsilon");
  positive(p.phi_a, "phi_a");
  positive(p.phi_b, "phi_b");
  positive(p.c1_alpha, "c1_alpha");
  positive(p.displacement_per_acceleration, "displacement_per_acceleration_s2");
  for (auto [v, key] : {std::pair{p.c2_alpha, "c2_alpha"}, {p.c1_beta, "c1_beta"}, {p.c2_beta, "c2_beta"},
                        {p.c1_gamma, "c1_gamma"}, {p.c2_gamma, "c2_gamma"}})
    if (!(v >= 0) || !std::isfinite(v)) problems.push_back(std::string(key) + ": must be >= 0");
  if (!(p.range_ratio > 1.0) || !std::isfinite(p.range_ratio))
    problems.push_back("range_ratio: must be > 1 (r = kappa d beyond the lattice distance)");
  for (auto [v, key] : {std::pair{p.bump_alpha, "bump_alpha"}, {p.bump_beta, "bump_beta"}})
    if (!(v > 0 && v < 1)) problems.push_back(std::string(key) + ": must be in (0, 1)");
  if (p.phi_a > p.phi_b) problems.push_back("phi_a: must be <= phi_b (else phi(0) != 0 and d is not the lattice distance)");
  if (!(p.obstacle_distance_ratio > 0) || !std::isfinite(p.obstacle_distance_ratio))
    problems.push_back("obstacle_distance_ratio: must be > 0");
  return problems;
}

}  // namespace swarm
