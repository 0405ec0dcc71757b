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

#include "core/formation_bending.hpp"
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
  // Planar point of each member (member order, m, in the shape's own frame)
  // when the formation was made from a named shape, else empty. Only the
  // process that resolves a shape uses it (assign_to_positions); it does not
  // cross a process boundary: the edges carry the formation.
  std::vector<Vec2> layout;
};

// Dense formation from a symmetric N x N matrix over `members` (eq. 58).
Formation formation_from_matrix(const std::vector<VehicleId>& members, VehicleId leader,
                                const Eigen::MatrixXd& desired_distance);

// The desired distance of a pair, if the formation constrains it.
std::optional<double> desired_distance(const Formation& formation, VehicleId a, VehicleId b);

// How the pair gains K_ij of eq. (17) are scaled with the formation's graph
// (docs/formation_stability.md). The position loop is linearly stable only
// while the largest eigenvalue of the formation's stiffness matrix stays below
// the critical value set by k1..k4; that eigenvalue grows with the number of
// neighbours, so an all-pairs formation of more than four vehicles diverges
// with Table I's K unless K shrinks with the degree.
//   kNone:   K_ij = K for every edge (the paper).
//   kDegree: K_ij = K * 4 / (d_i + d_j), d = number of formation edges of a
//            vehicle: the identity for the paper's three-vehicle delta
//            (d = 2 everywhere), symmetric in i and j so the pair forces stay
//            the gradient of one potential and the equilibria are unchanged.
enum class GainNormalisation { kNone, kDegree };

// K_ij for an edge between vehicles with d_i and d_j formation edges.
double normalised_pair_gain(double k, std::size_t degree_i, std::size_t degree_j, GainNormalisation mode);

// One formation edge as one vehicle sees it.
struct ConstrainedNeighbour {
  VehicleId id = 0;
  double distance = 0.0;  // L_ijd, m
  double k = 0.0;         // K_ij of eq. (17) for this edge, after normalisation
};

// One vehicle's view of a formation, precomputed once per formation change so
// the control cycle does no searching.
struct LocalFormation {
  VehicleId self = 0;
  bool is_member = false;
  bool is_leader = false;
  // L_igd of eq. (21): 0 for the leader, L_i1d for a follower bound to the
  // leader; empty (no goal term) for a follower with no edge to the leader.
  std::optional<double> goal_distance;
  std::vector<ConstrainedNeighbour> constrained;  // sorted by id
  PairGains gains;     // K (as given: the goal term's gain) and b of eq. (17)
  double collision_avoidance_distance = 1.0;
  // Straight triples with this vehicle (core/formation_bending.hpp): the
  // bending term across rows. Empty for a formation with no straight row
  // (the paper's delta) or with the term switched off.
  std::vector<BendingTriple> bending;
  double bending_saturation = 0.5;  // m, BendingParams::saturation_m
  double bending_trust = 0.25;      // BendingParams::trust
};

// RMS distance error (m) of the best planar layout up to which a formation
// counts as realisable: distances rounded to the centimetre (2.83 for 2 sqrt 2)
// pass, and it is 5x below the default settle tolerance (run.settle_tolerance_m, 0.05 m).
constexpr double kPlanarRealisabilityTolerance = 0.01;

LocalFormation local_formation(const Formation& formation, VehicleId self,
                               GainNormalisation normalisation = GainNormalisation::kDegree,
                               const BendingParams& bending = {});

// Structural problems with a formation, as human-readable messages naming the
// problem; empty when valid. `known_vehicles` (if non-empty) must contain every member.
// The distances must be realisable in the plane (check_planar_realisability,
// core/formation_realisability.hpp, within kPlanarRealisabilityTolerance): the message
// then names the distance that cannot be met and why.
std::vector<std::string> validate_formation(const Formation& formation,
                                            const std::vector<VehicleId>& known_vehicles = {});

}  // namespace swarm
