// Altitude (eq. 27) and yaw (eq. 28) PD laws of Section III-C, by hand values
// and in closed loop with the model of eqs. (2)-(7).
#include <gtest/gtest.h>

#include <cmath>

#include "core/altitude_yaw.hpp"
#include "core/quadrotor_dynamics.hpp"

namespace swarm {
namespace {

constexpr double kG = 9.81;

TEST(AltitudeThrust, HoverValueIsWeight) {
  const AltitudeParams p;
  for (double mass : {1.0, 0.5, 2.3}) EXPECT_DOUBLE_EQ(altitude_thrust(1.0, 1.0, 0.0, 0.0, 0.0, mass, kG, p), mass * kG);
}

TEST(AltitudeThrust, PdTermsOfEq27) {
  AltitudeParams p;
  p.kp = 2.0;
  p.kv = 2.8;
  // Below the setpoint by 0.5 m, climbing at 0.2 m/s: 2*0.5 - 2.8*0.2 + m g.
  EXPECT_NEAR(altitude_thrust(1.0, 0.5, 0.2, 0.0, 0.0, 1.0, kG, p), 1.0 - 0.56 + kG, 1e-12);
  // Above the setpoint: less than the weight; descending adds thrust.
  EXPECT_LT(altitude_thrust(1.0, 1.5, 0.0, 0.0, 0.0, 1.0, kG, p), kG);
  EXPECT_GT(altitude_thrust(1.0, 1.0, -0.3, 0.0, 0.0, 1.0, kG, p), kG);
}

TEST(AltitudeThrust, TiltCompensationKeepsVerticalAccelerationZero) {
  const AltitudeParams p;
  VehicleParams vehicle;
  vehicle.mass = 1.2;
  for (double theta : {-0.3, 0.0, 0.2, 0.4})
    for (double phi : {-0.25, 0.0, 0.1, 0.35}) {
      const double u = altitude_thrust(1.0, 1.0, 0.0, theta, phi, vehicle.mass, kG, p);
      EXPECT_NEAR(u, vehicle.mass * kG / (std::cos(theta) * std::cos(phi)), 1e-12);
      QuadState s;
      s.position.z() = 1.0;
      s.euler = {phi, theta, 0.7};  // yaw does not matter for eq. (4)
      QuadInput in;
      in.thrust = u;
      EXPECT_NEAR(quad_derivative(s, in, vehicle).velocity.z(), 0.0, 1e-12);
    }
}

TEST(AltitudeThrust, ClampedToZeroAndMaxRatio) {
  AltitudeParams p;
  p.max_thrust_ratio = 2.0;
  EXPECT_DOUBLE_EQ(altitude_thrust(100.0, 0.0, 0.0, 0.0, 0.0, 1.5, kG, p), 2.0 * 1.5 * kG);
  EXPECT_DOUBLE_EQ(altitude_thrust(0.0, 100.0, 0.0, 0.0, 0.0, 1.5, kG, p), 0.0);
  EXPECT_DOUBLE_EQ(altitude_thrust(1.0, 1.0, 50.0, 0.0, 0.0, 1.5, kG, p), 0.0);
  for (double z = -50; z <= 50; z += 0.5)
    for (double zdot = -20; zdot <= 20; zdot += 2.5) {
      const double u = altitude_thrust(1.0, z, zdot, 0.1, -0.2, 1.5, kG, p);
      EXPECT_GE(u, 0.0);
      EXPECT_LE(u, 2.0 * 1.5 * kG);
    }
  // Beyond 60 degrees the tilt factor is floored at min_tilt_cosine (finite thrust).
  p.max_thrust_ratio = 10.0;
  EXPECT_NEAR(altitude_thrust(1.0, 1.0, 0.0, 1.3, 1.2, 1.0, kG, p), kG / p.min_tilt_cosine, 1e-12);
  EXPECT_TRUE(std::isfinite(altitude_thrust(1.0, 1.0, 0.0, M_PI / 2, 0.0, 1.0, kG, p)));
}

TEST(YawTorque, SignsOfEq28) {
  YawParams p;
  p.kp = 4.0;
  p.kv = 3.0;
  EXPECT_DOUBLE_EQ(yaw_torque(0.0, 0.0, p), 0.0);
  EXPECT_DOUBLE_EQ(yaw_torque(0.1, 0.0, p), -0.4);
  EXPECT_DOUBLE_EQ(yaw_torque(-0.1, 0.0, p), 0.4);
  EXPECT_DOUBLE_EQ(yaw_torque(0.0, 0.2, p), -0.6);
  EXPECT_DOUBLE_EQ(yaw_torque(0.1, 0.2, p), -1.0);
}

// Take-off from the ground to z_d = 1 m: the model (2)-(7) at 1 kHz, eqs. (27)
// and (28) at 100 Hz with a zero-order hold, as the simulator runs them.
TEST(AltitudeClosedLoop, TakeOffSettlesWithinOneCentimetreWithoutOvershoot) {
  const AltitudeParams altitude;
  const YawParams yaw;
  VehicleParams vehicle;
  QuadState s;
  s.euler.z() = 0.5;  // start yawed: eq. (28) brings it back
  double highest = 0, last_outside = 0;
  const double dt = 1e-3;
  QuadInput in;
  for (int step = 0; step < 15000; ++step) {
    const double t = step * dt;
    if (step % 10 == 0) {
      in.thrust = altitude_thrust(1.0, s.position.z(), s.velocity.z(), s.euler.y(), s.euler.x(), vehicle.mass,
                                  vehicle.gravity, altitude);
      in.tau_psi = yaw_torque(s.euler.z(), s.euler_rates.z(), yaw);
    }
    s = rk4_step(s, in, vehicle, dt);
    highest = std::max(highest, s.position.z());
    if (std::abs(s.position.z() - 1.0) > 0.01) last_outside = t;
  }
  EXPECT_LT(highest, 1.1) << "overshoot above 10 %";
  EXPECT_LT(last_outside, 8.0) << "not settled within 1 cm";
  EXPECT_NEAR(s.position.z(), 1.0, 1e-3);
  EXPECT_NEAR(s.velocity.z(), 0.0, 1e-3);
  EXPECT_NEAR(s.euler.z(), 0.0, 1e-3);
  EXPECT_LT(s.position.head<2>().norm(), 1e-12) << "level: no horizontal drift";
}

}  // namespace
}  // namespace swarm
