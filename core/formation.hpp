#pragma once
// A formation: which vehicles, who leads, and the desired distances L_ijd of
// eq. (16) for the pairs it constrains (all pairs for the paper's matrix (58);
// a few neighbours each for a sparse formation).
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "core/potential_field.hpp"

namespace swarm {

using VehicleId = std::uint32_t;

struct FormationEdge {
  VehicleId id_i = 0;
  VehicleId id_j = 0;
  double distance = 0.0;  // L_ijd, m, > 0
};

struct Formation {
  std::string name = "custom";
  std::vector<VehicleId> members;
  VehicleId leader = 0;
  std::vector<FormationEdge> edges;      // each unordered pair at most once
  PairGains gains;                       // K_ij, b_ij of eq. (17), same for all pairs
  double collision_avoidance_distance = 1.0;  // m: unconstrained pairs repel below this
};

// Dense formation from a symmetric N x N matrix over `members` (eq. 58).
Formation formation_from_matrix(const std::vector<VehicleId>& members, VehicleId leader,
                                const Eigen::MatrixXd& desired_distance);

// The desired distance of a pair, if the formation constrains it.
std::optional<double> desired_distance(const Formation& formation, VehicleId a, VehicleId b);

// One vehicle's view of a formation, precomputed once per formation change so
// the control cycle does no searching.
struct LocalFormation {
  VehicleId self = 0;
  bool is_member = false;
  bool is_leader = false;
  // L_igd of eq. (21): 0 for the leader, L_i1d for a follower bound to the
  // leader; empty (no goal term) for a follower with no edge to the leader.
  std::optional<double> goal_distance;
  std::vector<std::pair<VehicleId, double>> constrained;  // (neighbour, L_ijd), sorted by id
  PairGains gains;
  double collision_avoidance_distance = 1.0;
};

LocalFormation local_formation(const Formation& formation, VehicleId self);

// Structural problems with a formation, as human-readable messages naming the
// problem; empty when valid. `known_vehicles` (if non-empty) must contain every member.
std::vector<std::string> validate_formation(const Formation& formation,
                                            const std::vector<VehicleId>& known_vehicles = {});

}  // namespace swarm
