#include "core/nested_saturation.hpp"

#include <algorithm>

namespace swarm {

double saturate(double s, double bound) {
  if (s < -bound) return -bound;  // eq. (38), corrected: the printed "s < b" is a typo
  if (s > bound) return bound;
  return s;
}

std::array<double, 4> chain_coordinates(const ChainState& x, const IntegratorChain& chain,
                                        const std::array<double, 4>& k) {
  const double k2 = k[1], k3 = k[2], k4 = k[3];
  const double a = chain.alpha, b = chain.beta, g = chain.gamma;
  const double z4 = x[3];                                                    // (45)
  const double z3 = z4 + (k4 / g) * x[2];                                    // (46)
  const double z2 = z3 + (k3 / g) * x[2] + k3 * k4 / (b * g) * x[1];         // (47)
  const double z1 = z2 + (k2 / g) * x[2] + k2 * (k3 + k4) / (b * g) * x[1]   // (48)
                    + k2 * k3 * k4 / (a * b * g) * x[0];
  return {z1, z2, z3, z4};
}

double nested_saturation(const ChainState& x, const IntegratorChain& chain, const NestedSaturationParams& p) {
  const auto z = chain_coordinates(x, chain, p.gains);
  // bound_for[i]: the bound wrapping the term of z_{i+1}.
  std::array<double, 4> bound_for = p.bounds;
  if (p.bounds_order == BoundsOrder::kB1Outermost) std::reverse(bound_for.begin(), bound_for.end());
  double inner = 0.0;
  for (int i = 0; i < 4; ++i) inner = saturate(p.gains[i] * z[i] + inner, bound_for[i]);  // (37)
  return -inner;
}

double pitch_torque(double force_x, double velocity_x, double theta, double theta_rate, double gravity,
                    const NestedSaturationParams& params) {
  const IntegratorChain chain{-1.0, gravity, 1.0};
  return nested_saturation({force_x, velocity_x, theta, theta_rate}, chain, params);  // (49)-(50)
}

double roll_torque(double force_y, double velocity_y, double phi, double phi_rate, double gravity,
                   const NestedSaturationParams& params) {
  const IntegratorChain chain{-1.0, -gravity, 1.0};
  return nested_saturation({force_y, velocity_y, phi, phi_rate}, chain, params);  // (56)-(57)
}

}  // namespace swarm
