#pragma once
// Safety layer between the potential-field force F_i of eq. (26) and the
// position controller of eqs. (49)-(57): a decentralised control-barrier
// filter that keeps every pair of vehicles (formation edge or not) and every
// vehicle and obstacle apart. Not in the paper; its equations and the reasons
// for each choice are in docs/safety.md. Pure: nothing is stored.
//
// The nested-saturation loop turns a constant force into a velocity,
// v = c F with c = 1 / (1/k1 + 1/k2 + 1/k3 + 1/k4) (its DC gain, see
// force_to_velocity_gain), so the filter works on the velocity u = c F that
// the force asks for:
//   minimise |u - c F|^2 subject to, for every vehicle j within range,
//     n_ij . u >= -gamma h_ij / 2                      (j cooperates)
//     n_ij . u >= -gamma h_ij + n_ij . v_j             (j does not)
// with h_ij = d_ij - D_s the barrier (d_ij the closest approach of the pair
// within `lookahead` seconds at the current relative velocity, D_s the safe
// distance) and n_ij the unit vector from j to i now. A
// cooperative neighbour (active, running the same filter) takes half of the
// constraint (share 1/2, reciprocal as in Wang, Ames and Egerstedt's safety
// barrier certificates): together d/dt h >= -gamma h, so h stays >= 0 in the
// velocity model. For a neighbour that does not cooperate (failsafe, waiting)
// this vehicle takes all of it, against the neighbour's measured velocity.
// Obstacles the same way with h = clearance - margin and share 1.
// The filtered force is u / c: the identity whenever c F already satisfies
// every constraint (nothing changes while vehicles keep their distance).
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "core/nested_saturation.hpp"
#include "core/potential_field.hpp"

namespace swarm {

struct SafetyFilterParams {
  bool enabled = true;
  double safe_distance = 0.6;    // D_s, m, centre to centre in the plane (> the world's collision distance)
  double obstacle_margin = 0.3;  // m kept from an obstacle's border
  // The barrier may shrink at most at alpha(h) = gamma h + beta h |h| (an odd,
  // increasing class-K function): gentle (gamma) close to the safe distance,
  // where a stiff barrier around the lagging position loop would oscillate,
  // and permissive (beta) far from it, so that ordinary flight never engages it.
  double decay_rate = 1.0;       // gamma, 1/s
  double decay_quadratic = 0.0;  // beta, 1/(m s)
  double lookahead = 1.0;        // s: distances are also predicted this far ahead (the loop's lag)
  // m/s^2 each vehicle is assumed to brake at after the lookahead; a pair
  // still closing then needs v_c^2 / (2 a) more room (a: the sum over the
  // vehicles that brake). 0: not modelled. Must not exceed what the position
  // loop can do (about 0.8-1.3 m/s^2 for Table I in Teel's order, docs/safety.md).
  double braking_deceleration = 0.5;
  double range = 6.0;            // m: vehicles and obstacle borders farther than this are ignored
  // When engaged, the nominal velocity gets a component to the right of each
  // approach: this fraction of its closing speed (tan of the sidestep angle).
  // Breaks the symmetric standstills a pure projection leaves (head-on pairs,
  // a vehicle pushed straight at an obstacle by the goal).
  double sidestep = 0.6;
  // m/s: when engaged, the filtered velocity stays inside the regular octagon
  // whose inscribed circle has this radius or the nominal speed |c F|,
  // whichever is more.
  double max_speed = 2.0;
};

// One other vehicle as the filter sees it.
struct SafetyNeighbour {
  Vec2 position = Vec2::Zero();  // m
  Vec2 velocity = Vec2::Zero();  // m/s
  bool cooperative = true;       // runs this filter (active); false: failsafe or waiting
};

struct SafetyResult {
  Vec2 force = Vec2::Zero();     // filtered F_i, m (equal to the input when nothing is active)
  std::uint32_t active = 0;      // constraints that bind at the solution
  bool feasible = true;          // false: no velocity met every constraint; the least-violating one is used
  double min_barrier = 1e9;      // smallest h over the constraints considered, m (negative: already too close)
};

// DC gain of the linearised nested-saturation loop from the force (a
// position offset, eq. 50) to the velocity it settles at: 1 / sum(1/k_i),
// 0.2377 1/s for Table I.
double force_to_velocity_gain(const NestedSaturationParams& position);

// The filter for one vehicle at `self_position` moving at `self_velocity`
// whose potential field asks for `force`.
SafetyResult safety_filter(const Vec2& self_position, const Vec2& self_velocity, const Vec2& force,
                           const std::vector<SafetyNeighbour>& neighbours, const std::vector<Obstacle>& obstacles,
                           const NestedSaturationParams& position, const SafetyFilterParams& params);

// How far away, now, a vehicle can be that safety_filter takes in, when the
// pair's relative planar speed is at most `relative_speed` (m/s): range, plus
// the lookahead times that speed, plus the braking distance at one vehicle's
// braking_deceleration (a lower bound of the barrier distance, which reaches
// beyond range for a fast closing pair), with a relative margin for rounding.
// A neighbour farther away than this is skipped by the filter. 0 when the
// filter is off; infinity when the bound is not finite.
double safety_search_radius(const SafetyFilterParams& params, double relative_speed);

// A half-plane a . u >= b in velocity space (|a| = 1).
struct VelocityConstraint {
  Vec2 normal = Vec2::UnitX();
  double bound = 0.0;  // m/s
};

// Exact minimiser of |u - nominal|^2 over the half-planes (a 2-D quadratic
// programme: the optimum is the nominal point, a projection on one line or
// the corner of two). When the intersection is empty, the candidate with the
// smallest largest violation. `active` counts the constraints tight at the result.
Vec2 closest_feasible_velocity(const Vec2& nominal, const std::vector<VelocityConstraint>& constraints,
                               bool* feasible = nullptr, std::uint32_t* active = nullptr);

}  // namespace swarm
