#pragma once
// Quadrotor model of Section II, eqs. (2)-(7), with yaw, integrated by
// classical RK4 at a fixed step. Angular inputs act directly as Euler-angle
// accelerations (the paper's simplified model with unit inertia).
#include <Eigen/Core>

namespace swarm {

struct VehicleParams {
  double mass = 1.0;      // m, kg (Table I)
  double gravity = 9.81;  // g, m/s^2 (Table I)
  bool ground_contact = true;  // z >= 0: a vehicle cannot fall through the ground
};

struct QuadState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();     // xi = (x, y, z), m
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();     // m/s
  Eigen::Vector3d euler = Eigen::Vector3d::Zero();        // eta = (phi, theta, psi), rad
  Eigen::Vector3d euler_rates = Eigen::Vector3d::Zero();  // rad/s
};

struct QuadInput {
  double thrust = 0.0;     // u, N
  double tau_theta = 0.0;  // rad/s^2, eq. (6)
  double tau_phi = 0.0;    // rad/s^2, eq. (7)
  double tau_psi = 0.0;    // rad/s^2, eq. (5)
};

// Time derivative of the state under eqs. (2)-(7) (no ground contact).
QuadState quad_derivative(const QuadState& state, const QuadInput& input, const VehicleParams& params);

// One RK4 step of dt seconds with the input held constant; then ground contact.
QuadState rk4_step(const QuadState& state, const QuadInput& input, const VehicleParams& params, double dt);

// Translational + potential energy m|v|^2/2 + m g z, J (conserved with u = 0).
double mechanical_energy(const QuadState& state, const VehicleParams& params);

}  // namespace swarm
