#pragma once
// Constants the core modules and the nodes share, so each is written once.

namespace swarm {

inline constexpr double kPi = 3.14159265358979323846;

// Simulated times are sums of tick periods (0.01 s added thousands of times),
// so a time meant to equal a deadline can miss it by a few ulps. Two times
// closer than this are the same instant: `t + kTimeEpsilon_s >= deadline`
// is "t reached the deadline". 1 ns, far below any tick period.
inline constexpr double kTimeEpsilon_s = 1e-9;

}  // namespace swarm
