#include "core/altitude_yaw.hpp"

#include <algorithm>
#include <cmath>

namespace swarm {

double altitude_thrust(double z_desired, double z, double z_rate, double theta, double phi, double mass,
                       double gravity, const AltitudeParams& p) {
  const double tilt = std::max(std::cos(theta) * std::cos(phi), p.min_tilt_cosine);
  const double u = ((p.kp * (z_desired - z) - p.kv * z_rate) + mass * gravity) / tilt;  // eq. (27)
  return std::clamp(u, 0.0, p.max_thrust_ratio * mass * gravity);
}

double yaw_torque(double psi, double psi_rate, const YawParams& p) {
  return -p.kp * psi - p.kv * psi_rate;  // eq. (28)
}

}  // namespace swarm
