#include "core/safety_filter.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/constants.hpp"

namespace swarm {
namespace {

constexpr double kTolerance = 1e-9;  // m/s: a constraint met to this is met

double violation(const Vec2& u, const VelocityConstraint& c) { return c.bound - c.normal.dot(u); }

double worst_violation(const Vec2& u, const std::vector<VelocityConstraint>& constraints) {
  double worst = -std::numeric_limits<double>::infinity();
  for (const auto& c : constraints) worst = std::max(worst, violation(u, c));
  return worst;
}

// Barrier geometry of one pair (or vehicle and obstacle centre): the normal
// is the direction of the separation now; the distance is the closest
// approach within the lookahead at the current relative velocity (a pair about
// to close is treated as closed). Predicting the end point instead would flip
// the normal of a pair whose prediction passes through the other.
//
// If the pair is still closing at the end of the lookahead, it needs room to
// stop as well: the saturated position loop changes a vehicle's velocity at a
// bounded rate (docs/safety.md, "Braking"), so closing at v_c with the pair
// braking at `braking` (the sum over the vehicles that brake) takes
// v_c^2 / (2 braking) more. Without this term the
// filter treats the velocity as taken up within the lookahead, whatever the
// speed: a pair closing at 1.9 m/s first came within the barrier 1.3 s before
// contact and, braking at the loop's 0.6-0.8 m/s^2, met at 0.23 m (campaign
// seed 36). The set d - v_c^2 / (2 braking) >= D_s is the safe set of Wang,
// Ames and Egerstedt's barrier for acceleration-limited vehicles.
struct Barrier {
  double distance;
  Vec2 normal;
};
Barrier barrier_geometry(const Vec2& separation, const Vec2& relative_velocity, double lookahead, double braking) {
  const double now = separation.norm();
  const Vec2 normal = now > kCoincidentDistance ? Vec2(separation / now) : Vec2::UnitX();  // coincident: +x, deterministic
  const double speed2 = relative_velocity.squaredNorm();
  double t = 0.0;
  if (speed2 > 1e-12) t = std::clamp(-separation.dot(relative_velocity) / speed2, 0.0, lookahead);
  const Vec2 ahead = separation + t * relative_velocity;
  double distance = ahead.norm();
  if (braking > 0.0 && distance > kCoincidentDistance) {
    const double closing = -ahead.dot(relative_velocity) / distance;  // > 0 only if t is the lookahead
    if (closing > 0.0) distance -= closing * closing / (2.0 * braking);
  }
  return {distance, normal};
}

// alpha(h): the fastest the barrier h may shrink (m/s).
double barrier_rate(double h, const SafetyFilterParams& p) { return p.decay_rate * h + p.decay_quadratic * h * std::abs(h); }

// Right of the heading towards the other (-n): both of a head-on pair turn to
// their own right and pass each other, instead of stopping nose to nose.
Vec2 right_of_approach(const Vec2& normal) { return Vec2(-normal.y(), normal.x()); }

}  // namespace

double force_to_velocity_gain(const NestedSaturationParams& position) {
  double sum = 0.0;
  for (double k : position.gains) sum += 1.0 / k;
  return 1.0 / sum;
}

double safety_search_radius(const SafetyFilterParams& p, double relative_speed) {
  if (!p.enabled) return 0.0;
  // barrier_geometry: the closest approach within the lookahead is at least
  // now - lookahead |v|, and the braking term takes at most |v|^2 / (2 braking)
  // with braking >= braking_deceleration; the filter keeps a vehicle whose
  // min(now, barrier distance) is within range.
  const double speed = std::max(relative_speed, 0.0);
  double radius = p.range + std::max(p.lookahead, 0.0) * speed;
  if (p.braking_deceleration > 0.0) radius += speed * speed / (2.0 * p.braking_deceleration);
  radius = radius * (1.0 + 1e-9) + 1e-9;
  return std::isfinite(radius) ? radius : std::numeric_limits<double>::infinity();
}

Vec2 closest_feasible_velocity(const Vec2& nominal, const std::vector<VelocityConstraint>& constraints,
                               bool* feasible, std::uint32_t* active) {
  std::vector<Vec2> candidates{nominal};
  for (const auto& c : constraints) {
    const double v = violation(nominal, c);
    if (v > 0) candidates.push_back(nominal + v * c.normal);  // projection on the line a.u = b
  }
  if (candidates.size() > 1) {
    for (std::size_t m = 0; m < constraints.size(); ++m)
      for (std::size_t l = m + 1; l < constraints.size(); ++l) {
        const Vec2& a = constraints[m].normal;
        const Vec2& b = constraints[l].normal;
        const double det = a.x() * b.y() - a.y() * b.x();
        if (std::abs(det) < 1e-12) continue;  // parallel lines: no corner
        const double bm = constraints[m].bound, bl = constraints[l].bound;
        candidates.emplace_back((bm * b.y() - bl * a.y()) / det, (a.x() * bl - b.x() * bm) / det);
      }
  }
  const Vec2* best = nullptr;
  double best_cost = std::numeric_limits<double>::infinity();
  for (const Vec2& u : candidates) {
    if (worst_violation(u, constraints) > kTolerance) continue;
    const double cost = (u - nominal).squaredNorm();
    if (cost < best_cost) { best_cost = cost; best = &u; }
  }
  const bool found = best != nullptr;
  if (!found) {  // empty intersection: the least-violating candidate, then the nearest
    double best_worst = std::numeric_limits<double>::infinity();
    for (const Vec2& u : candidates) {
      const double w = worst_violation(u, constraints);
      const double cost = (u - nominal).squaredNorm();
      if (w < best_worst - kTolerance || (w < best_worst + kTolerance && cost < best_cost)) {
        best_worst = std::min(best_worst, w);
        best_cost = cost;
        best = &u;
      }
    }
  }
  if (feasible) *feasible = found;
  if (active) {
    *active = 0;
    if (best != &candidates.front())
      for (const auto& c : constraints)
        if (std::abs(violation(*best, c)) <= 1e-7) ++*active;
  }
  return *best;
}

SafetyResult safety_filter(const Vec2& self_position, const Vec2& self_velocity, const Vec2& force,
                           const std::vector<SafetyNeighbour>& neighbours, const std::vector<Obstacle>& obstacles,
                           const NestedSaturationParams& position, const SafetyFilterParams& p) {
  SafetyResult out;
  out.force = force;
  if (!p.enabled) return out;
  const double c = force_to_velocity_gain(position);
  std::vector<VelocityConstraint> constraints;
  for (const SafetyNeighbour& n : neighbours) {
    const Vec2 separation = self_position - n.position;
    // Both brake if the other runs this filter; otherwise only this vehicle does.
    const double braking = n.cooperative ? 2.0 * p.braking_deceleration : p.braking_deceleration;
    const Barrier b = barrier_geometry(separation, self_velocity - n.velocity, p.lookahead, braking);
    // Range on the barrier's distance, not today's: a pair closing fast from
    // beyond range_m may already need all of its room to stop.
    if (std::min(separation.norm(), b.distance) > p.range) continue;
    const double h = b.distance - p.safe_distance;
    out.min_barrier = std::min(out.min_barrier, h);
    if (n.cooperative) constraints.push_back({b.normal, -0.5 * barrier_rate(h, p)});  // reciprocal half
    else constraints.push_back({b.normal, -barrier_rate(h, p) + b.normal.dot(n.velocity)});
  }
  for (const Obstacle& o : obstacles) {
    const Vec2 separation = self_position - o.center;
    const Barrier b = barrier_geometry(separation, self_velocity, p.lookahead, p.braking_deceleration);
    if (std::min(separation.norm(), b.distance) - o.radius > p.range) continue;
    const double h = b.distance - o.radius - p.obstacle_margin;
    out.min_barrier = std::min(out.min_barrier, h);
    constraints.push_back({b.normal, -barrier_rate(h, p)});
  }
  if (constraints.empty()) return out;
  Vec2 nominal = c * force;
  if (worst_violation(nominal, constraints) <= 0) return out;  // the paper's law, untouched
  // Engaged: add a sidestep to the right of every approach the nominal
  // velocity makes (its closing component times tan(sidestep angle)), so that
  // the optimum is not a standstill in front of a vehicle or an obstacle.
  Vec2 sidestep = Vec2::Zero();
  for (const auto& k : constraints) {
    const double excess = k.bound - k.normal.dot(nominal);  // what the projection will remove along n
    if (excess > 0 && k.normal.dot(nominal) < 0) sidestep += excess * p.sidestep * right_of_approach(k.normal);
  }
  // Speed bound: the corner of two nearly parallel constraint lines can lie
  // far out, and a crowd's sidesteps add up; either flung a vehicle at
  // 12 m/s into the arena (campaign seed 37, before this bound). The filter
  // may go as fast as the paper's law asked or max_speed, whichever is more,
  // on a regular octagon (so the QP stays linear).
  const double speed_bound = std::max(p.max_speed, nominal.norm());
  nominal += sidestep;
  for (int k = 0; k < 8; ++k) {
    const double angle = kPi / 4 * k;
    constraints.push_back({Vec2(-std::cos(angle), -std::sin(angle)), -speed_bound});
  }
  const Vec2 u = closest_feasible_velocity(nominal, constraints, &out.feasible, &out.active);
  out.force = u / c;
  return out;
}

}  // namespace swarm
