#include "core/quadrotor_dynamics.hpp"

#include <cmath>

namespace swarm {
namespace {

QuadState add_scaled(const QuadState& s, const QuadState& d, double h) {
  QuadState r;
  r.position = s.position + h * d.position;
  r.velocity = s.velocity + h * d.velocity;
  r.euler = s.euler + h * d.euler;
  r.euler_rates = s.euler_rates + h * d.euler_rates;
  return r;
}

}  // namespace

QuadState quad_derivative(const QuadState& s, const QuadInput& in, const VehicleParams& p) {
  const double phi = s.euler.x(), theta = s.euler.y(), psi = s.euler.z();
  const double cphi = std::cos(phi), sphi = std::sin(phi);
  const double cth = std::cos(theta), sth = std::sin(theta);
  const double cpsi = std::cos(psi), spsi = std::sin(psi);
  const double accel = in.thrust / p.mass;
  QuadState d;
  d.position = s.velocity;
  d.velocity.x() = accel * (cpsi * sth * cphi + spsi * sphi);   // eq. (2)
  d.velocity.y() = accel * (spsi * sth * cphi - cpsi * sphi);   // eq. (3)
  d.velocity.z() = accel * cth * cphi - p.gravity;              // eq. (4)
  d.euler = s.euler_rates;
  d.euler_rates = Eigen::Vector3d(in.tau_phi, in.tau_theta, in.tau_psi);  // eqs. (5)-(7)
  return d;
}

QuadState rk4_step(const QuadState& s, const QuadInput& in, const VehicleParams& p, double dt) {
  const QuadState k1 = quad_derivative(s, in, p);
  const QuadState k2 = quad_derivative(add_scaled(s, k1, dt / 2), in, p);
  const QuadState k3 = quad_derivative(add_scaled(s, k2, dt / 2), in, p);
  const QuadState k4 = quad_derivative(add_scaled(s, k3, dt), in, p);
  QuadState next;
  next.position = s.position + dt / 6 * (k1.position + 2 * k2.position + 2 * k3.position + k4.position);
  next.velocity = s.velocity + dt / 6 * (k1.velocity + 2 * k2.velocity + 2 * k3.velocity + k4.velocity);
  next.euler = s.euler + dt / 6 * (k1.euler + 2 * k2.euler + 2 * k3.euler + k4.euler);
  next.euler_rates =
      s.euler_rates + dt / 6 * (k1.euler_rates + 2 * k2.euler_rates + 2 * k3.euler_rates + k4.euler_rates);
  if (p.ground_contact && next.position.z() <= 0.0) {
    // Resting on the ground: no penetration, no horizontal sliding.
    next.position.z() = 0.0;
    if (next.velocity.z() < 0.0) next.velocity.setZero();
    if (next.velocity.z() <= 0.0) next.velocity.head<2>().setZero();
  }
  return next;
}

double mechanical_energy(const QuadState& s, const VehicleParams& p) {
  return 0.5 * p.mass * s.velocity.squaredNorm() + p.mass * p.gravity * s.position.z();
}

}  // namespace swarm
