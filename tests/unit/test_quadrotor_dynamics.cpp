// Quadrotor model of Section II, eqs. (2)-(7), and its RK4 integrator, checked
// against closed forms (hover, ballistic flight, constant torque), against the
// rotation-matrix form of the thrust direction, and for RK4's fourth order.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "core/quadrotor_dynamics.hpp"

namespace swarm {
namespace {

double state_distance(const QuadState& a, const QuadState& b) {
  return std::sqrt((a.position - b.position).squaredNorm() + (a.velocity - b.velocity).squaredNorm() +
                   (a.euler - b.euler).squaredNorm() + (a.euler_rates - b.euler_rates).squaredNorm());
}

QuadState integrate(QuadState s, const QuadInput& in, const VehicleParams& p, double dt, double duration) {
  const int steps = static_cast<int>(std::lround(duration / dt));
  for (int i = 0; i < steps; ++i) s = rk4_step(s, in, p, dt);
  return s;
}

TEST(QuadDynamics, HoverEquilibriumStaysPutForTenSeconds) {
  for (double mass : {1.0, 1.3, 0.27}) {
    VehicleParams p;
    p.mass = mass;
    QuadState s;
    s.position = {1.0, -2.0, 3.0};
    const QuadState start = s;
    QuadInput in;
    in.thrust = mass * p.gravity;  // u = m g, zero torques, level
    const QuadState end = integrate(s, in, p, 1e-3, 10.0);
    EXPECT_LT((end.position - start.position).norm(), 1e-9) << mass;
    EXPECT_LT(end.velocity.norm(), 1e-9) << mass;
    EXPECT_EQ(end.euler, Eigen::Vector3d::Zero());
    EXPECT_EQ(end.euler_rates, Eigen::Vector3d::Zero());
  }
}

TEST(QuadDynamics, BallisticFlightMatchesClosedFormAndConservesEnergy) {
  VehicleParams p;
  p.ground_contact = false;
  QuadState s;
  s.position = {0.5, -1.0, 20.0};
  s.velocity = {1.0, 2.0, 3.0};
  s.euler = {0.2, -0.1, 0.4};  // attitude is irrelevant with u = 0
  const QuadInput none;        // u = 0
  const double e0 = mechanical_energy(s, p);
  EXPECT_NEAR(e0, 0.5 * 14.0 + 9.81 * 20.0, 1e-12);
  const double dt = 1e-3;
  double worst_energy = 0, worst_position = 0;
  for (int i = 1; i <= 2500; ++i) {
    s = rk4_step(s, none, p, dt);
    const double t = i * dt;
    worst_energy = std::max(worst_energy, std::abs(mechanical_energy(s, p) - e0));
    const Eigen::Vector3d expected(0.5 + 1.0 * t, -1.0 + 2.0 * t, 20.0 + 3.0 * t - 0.5 * 9.81 * t * t);
    worst_position = std::max(worst_position, (s.position - expected).norm());
  }
  EXPECT_LT(worst_energy, 1e-9);
  EXPECT_LT(worst_position, 1e-9);
  EXPECT_NEAR(s.velocity.z(), 3.0 - 9.81 * 2.5, 1e-9);
  EXPECT_LT(s.position.z(), 0.0) << "no ground contact: the vehicle falls below z = 0";
}

TEST(QuadDynamics, ConstantTorqueGivesHalfTauTSquared) {
  VehicleParams p;
  p.ground_contact = false;
  QuadInput in;
  in.tau_phi = 0.3;
  in.tau_theta = -0.2;
  in.tau_psi = 0.1;
  const double t = 1.7;
  const QuadState end = integrate(QuadState{}, in, p, 1e-2, t);
  EXPECT_NEAR(end.euler.x(), 0.5 * 0.3 * t * t, 1e-12);   // eq. (7)
  EXPECT_NEAR(end.euler.y(), -0.5 * 0.2 * t * t, 1e-12);  // eq. (6)
  EXPECT_NEAR(end.euler.z(), 0.5 * 0.1 * t * t, 1e-12);   // eq. (5)
  EXPECT_NEAR(end.euler_rates.x(), 0.3 * t, 1e-12);
  EXPECT_NEAR(end.euler_rates.y(), -0.2 * t, 1e-12);
  EXPECT_NEAR(end.euler_rates.z(), 0.1 * t, 1e-12);
}

TEST(QuadDerivative, HandValuesWithYaw) {
  VehicleParams p;
  p.mass = 2.0;
  QuadInput in;
  in.thrust = 10.0;  // u/m = 5
  QuadState s;
  // psi = pi/2 turns the pitch tilt from x to y: eq. (2) -> 0, eq. (3) -> (u/m) sin(theta).
  s.euler = {0.0, 0.1, M_PI / 2};
  QuadState d = quad_derivative(s, in, p);
  EXPECT_NEAR(d.velocity.x(), 0.0, 1e-15);
  EXPECT_NEAR(d.velocity.y(), 0.4991670832341408, 1e-14);
  EXPECT_NEAR(d.velocity.z(), -4.834979173609871, 1e-14);
  // psi = 0 reduces to eqs. (8)-(10): y'' = -(u/m) sin(phi).
  s.euler = {0.2, 0.0, 0.0};
  d = quad_derivative(s, in, p);
  EXPECT_NEAR(d.velocity.x(), 0.0, 1e-15);
  EXPECT_NEAR(d.velocity.y(), -0.9933466539753061, 1e-14);
  EXPECT_NEAR(d.velocity.z(), -4.909667110793793, 1e-14);
  // General attitude (values computed by hand from eqs. (2)-(4)).
  s.euler = {0.3, -0.2, 0.7};
  s.velocity = {1.0, 2.0, 3.0};
  s.euler_rates = {0.4, 0.5, 0.6};
  in.tau_phi = 0.01;
  in.tau_theta = 0.02;
  in.tau_psi = 0.03;
  d = quad_derivative(s, in, p);
  EXPECT_NEAR(d.velocity.x(), 0.226076548252266, 1e-14);
  EXPECT_NEAR(d.velocity.y(), -1.741481503500684, 1e-14);
  EXPECT_NEAR(d.velocity.z(), -5.128533182079004, 1e-14);
  EXPECT_EQ(d.position, s.velocity);
  EXPECT_EQ(d.euler, s.euler_rates);
  EXPECT_EQ(d.euler_rates, Eigen::Vector3d(0.01, 0.02, 0.03));  // (phi, theta, psi)'' = (tau_phi, tau_theta, tau_psi)
}

TEST(QuadDerivative, ThrustAlongBodyZOfZYXRotation) {
  // Eqs. (2)-(4) are m xi'' = u R e3 - m g e3 with R = Rz(psi) Ry(theta) Rx(phi).
  VehicleParams p;
  p.mass = 1.5;
  QuadInput in;
  in.thrust = 17.0;
  for (double phi = -0.6; phi <= 0.6; phi += 0.3)
    for (double theta = -0.6; theta <= 0.6; theta += 0.3)
      for (double psi = -3.0; psi <= 3.0; psi += 0.75) {
        QuadState s;
        s.euler = {phi, theta, psi};
        const Eigen::Matrix3d R = (Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ()) *
                                   Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitY()) *
                                   Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitX()))
                                      .toRotationMatrix();
        const Eigen::Vector3d expected = in.thrust / p.mass * R.col(2) - Eigen::Vector3d(0, 0, p.gravity);
        EXPECT_LT((quad_derivative(s, in, p).velocity - expected).norm(), 1e-13);
      }
}

TEST(Rk4, FourthOrderConvergence) {
  VehicleParams p;
  p.ground_contact = false;
  QuadState s;
  s.position = {0, 0, 5};
  s.velocity = {0.5, -0.3, 0.1};
  s.euler = {0.1, -0.2, 0.3};
  s.euler_rates = {0.5, -0.4, 0.3};
  QuadInput in;
  in.thrust = 12.0;
  in.tau_phi = 0.3;
  in.tau_theta = -0.2;
  in.tau_psi = 0.1;
  const double duration = 2.0;
  const QuadState reference = integrate(s, in, p, 1e-4, duration);
  const double e_coarse = state_distance(integrate(s, in, p, 0.04, duration), reference);
  const double e_mid = state_distance(integrate(s, in, p, 0.02, duration), reference);
  const double e_fine = state_distance(integrate(s, in, p, 0.01, duration), reference);
  ASSERT_GT(e_fine, 1e-11) << "error too close to round-off to measure the order";
  EXPECT_GT(e_coarse / e_mid, 10.0);
  EXPECT_LT(e_coarse / e_mid, 22.0);
  EXPECT_GT(e_mid / e_fine, 10.0);
  EXPECT_LT(e_mid / e_fine, 22.0);
}

TEST(Rk4, GroundContactPreventsNegativeAltitude) {
  VehicleParams p;  // ground_contact = true
  QuadState s;
  s.position = {1.0, 2.0, 0.05};
  s.velocity = {0.5, -0.5, -1.0};
  const QuadInput none;
  double lowest = 1e9;
  for (int i = 0; i < 2000; ++i) {
    s = rk4_step(s, none, p, 1e-3);
    lowest = std::min(lowest, s.position.z());
  }
  EXPECT_GE(lowest, 0.0);
  EXPECT_EQ(s.position.z(), 0.0);
  EXPECT_EQ(s.velocity, Eigen::Vector3d::Zero()) << "resting on the ground, no sliding";
  // Thrust below weight keeps it down; above weight lifts it off.
  QuadInput weak;
  weak.thrust = 0.5 * p.mass * p.gravity;
  const QuadState still = integrate(s, weak, p, 1e-3, 1.0);
  EXPECT_EQ(still.position.z(), 0.0);
  QuadInput strong;
  strong.thrust = 1.2 * p.mass * p.gravity;
  const QuadState lifted = integrate(s, strong, p, 1e-3, 1.0);
  EXPECT_NEAR(lifted.position.z(), 0.5 * 0.2 * p.gravity, 1e-3);
}

}  // namespace
}  // namespace swarm
