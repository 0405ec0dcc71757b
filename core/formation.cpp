#include "core/formation.hpp"

#include "core/formation_realisability.hpp"
#include "core/formation_shapes.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

namespace swarm {

Formation formation_from_matrix(const std::vector<VehicleId>& members, VehicleId leader,
                                const Eigen::MatrixXd& desired) {
  Formation f;
  f.members = members;
  f.leader = leader;
  for (std::size_t a = 0; a < members.size(); ++a)
    for (std::size_t b = a + 1; b < members.size(); ++b)
      f.edges.push_back({members[a], members[b], desired(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b))});
  return f;
}

std::optional<double> desired_distance(const Formation& f, VehicleId a, VehicleId b) {
  for (const auto& e : f.edges)
    if ((e.id_i == a && e.id_j == b) || (e.id_i == b && e.id_j == a)) return e.distance;
  return std::nullopt;
}

double normalised_pair_gain(double k, std::size_t degree_i, std::size_t degree_j, GainNormalisation mode) {
  if (mode == GainNormalisation::kNone || degree_i + degree_j == 0) return k;
  return k * 4.0 / static_cast<double>(degree_i + degree_j);
}

LocalFormation local_formation(const Formation& f, VehicleId self, GainNormalisation normalisation,
                               const BendingParams& bending) {
  LocalFormation local;
  local.self = self;
  local.gains = f.gains;
  local.collision_avoidance_distance = f.collision_avoidance_distance;
  local.is_member = std::find(f.members.begin(), f.members.end(), self) != f.members.end();
  if (!local.is_member) return local;
  local.is_leader = (self == f.leader);
  std::map<VehicleId, std::size_t> degree;  // every agent holds the whole formation, so it knows its neighbours' degrees
  for (const auto& e : f.edges) {
    ++degree[e.id_i];
    ++degree[e.id_j];
  }
  for (const auto& e : f.edges) {
    if (e.id_i != self && e.id_j != self) continue;
    const VehicleId other = e.id_i == self ? e.id_j : e.id_i;
    local.constrained.push_back(
        {other, e.distance, normalised_pair_gain(f.gains.k, degree[self], degree[other], normalisation)});
  }
  std::sort(local.constrained.begin(), local.constrained.end(),
            [](const ConstrainedNeighbour& a, const ConstrainedNeighbour& b) { return a.id < b.id; });
  local.bending = straight_triples_of(f, self, bending);
  local.bending_saturation = bending.saturation_m;
  local.bending_trust = bending.trust;
  if (local.is_leader) {
    local.goal_distance = 0.0;  // L_1gd = 0 (note after eq. 21)
  } else {
    for (const auto& n : local.constrained)
      if (n.id == f.leader) local.goal_distance = n.distance;  // L_igd = L_i1d
  }
  return local;
}

std::vector<std::string> validate_formation(const Formation& f, const std::vector<VehicleId>& known) {
  std::vector<std::string> problems;
  auto say = [&problems](const std::string& s) { problems.push_back(s); };
  if (f.members.empty()) say("formation has no members");
  std::set<VehicleId> members;
  for (VehicleId id : f.members) {
    if (id == 0) say("formation member id 0 is not a vehicle id (ids start at 1)");
    if (!members.insert(id).second) say("formation lists vehicle " + std::to_string(id) + " twice");
    if (!known.empty() && std::find(known.begin(), known.end(), id) == known.end())
      say("formation names unknown vehicle " + std::to_string(id));
  }
  if (f.leader == 0) say("formation has no leader");
  else if (!members.count(f.leader)) say("formation leader " + std::to_string(f.leader) + " is not a member");
  if (!(std::isfinite(f.gains.k) && f.gains.k > 0)) say("formation gain k must be a positive number");
  if (!(std::isfinite(f.gains.b) && f.gains.b > 0)) say("formation gain b must be a positive number");
  // K b bounds every pair force (eq. 17); the law sums them, so a product that
  // overflows (found by fuzz/fuzz_samples: k = 7e228, b = 6e247) made the
  // commands NaN. 1e6 m is five orders of magnitude above Table I's 4.2 m.
  constexpr double kMaxPairForce = 1e6;
  if (std::isfinite(f.gains.k) && std::isfinite(f.gains.b) && f.gains.k > 0 && f.gains.b > 0 &&
      !(f.gains.k * f.gains.b <= kMaxPairForce))
    say("formation gains k * b (the largest pair force, eq. 17) must be <= 1e6 m");
  if (!(std::isfinite(f.collision_avoidance_distance) && f.collision_avoidance_distance >= 0))
    say("collision_avoidance_distance must be a finite number >= 0");
  std::map<std::pair<VehicleId, VehicleId>, double> pairs;
  for (const auto& e : f.edges) {
    const std::string name = "distance " + std::to_string(e.id_i) + "-" + std::to_string(e.id_j);
    if (e.id_i == e.id_j) { say(name + " pairs a vehicle with itself"); continue; }
    if (!members.count(e.id_i) || !members.count(e.id_j)) say(name + " names a vehicle that is not a member");
    if (!std::isfinite(e.distance)) say(name + " is not a finite number");
    else if (e.distance <= 0) say(name + " must be > 0 (got " + std::to_string(e.distance) + ")");
    const auto key = std::minmax(e.id_i, e.id_j);
    if (!pairs.emplace(key, e.distance).second) say(name + " is given twice");
  }
  // The distances must be met by points in the plane: the triangle
  // inequality on every triangle is not enough (4 vehicles all 2 m apart
  // pass it and need 3 dimensions). Only once every edge is well formed.
  if (problems.empty() && !f.edges.empty()) {
    const RealisabilityReport report = check_planar_realisability(f, kPlanarRealisabilityTolerance);
    if (!report.realisable) say("formation cannot be held in the plane: " + report.problem);
  }
  return problems;
}

}  // namespace swarm
