#pragma once
// Named formation shapes: the desired distance set for N vehicles, and a check
// that a distance set is realisable in the plane. Pure geometry, no I/O.
#include <string>
#include <vector>

#include "core/formation.hpp"

namespace swarm {

// Shapes known to make_shape, for --help texts and error messages.
const std::vector<std::string>& shape_names();  // line, delta, grid, ring, wedge, hexagon

struct ShapeOptions {
  double spacing = 2.0;  // m: nearest-neighbour distance
  // Dense: every pair constrained (the paper's style, fine up to ~10 vehicles).
  // Sparse: each vehicle bound to a few neighbours so that the shape is still
  // rigid (nearest lattice neighbours plus braces); unconstrained pairs only repel.
  // Auto: dense up to 9 vehicles, sparse beyond.
  enum class Density { kAuto, kDense, kSparse } density = Density::kAuto;
};

// Planar points of the shape in its own frame (m). Point 0 is the leader's and
// sits at the origin; the shape trails behind it along -x. The smallest
// pairwise distance is exactly `spacing`; no two points coincide.
//   line     points on a straight line, the leader at one end (>= 2 points)
//   delta    triangular lattice filled row by row behind the leader at the
//            apex; 3 points are the equilateral triangle (>= 3 points)
//   grid     square lattice, ceil(sqrt(N)) columns, the last row centred (>= 2)
//   ring     regular polygon of side `spacing` (>= 3 points)
//   wedge    V of 90 degrees, the leader at the apex, the others alternating
//            left arm, right arm, one spacing further out each pair (>= 2)
//   hexagon  hexagonal lattice: the leader at the centre, then complete rings
//            of 6, 12, 18 ... points, the last ring filled as a contiguous arc (>= 2)
// Throws std::invalid_argument for an unknown name (the message lists the
// known ones), too few points, or a spacing that is not a positive number.
std::vector<Vec2> shape_points(const std::string& name, std::size_t count, double spacing);

// Formation with edges from the shape's points. The leader (members[0] unless
// `leader` names another member) takes point 0, the other members take points
// 1, 2, ... in their order. The leader keeps its value: a leader that is not a
// member is left for validate_formation to report. Edges are listed with
// id_i before id_j in member order; gains and collision_avoidance_distance
// keep their defaults.
//   dense:  every pair, at its exact distance.
//   sparse: every pair at the nearest-neighbour distance (within 1 %), then the
//           next distance shell as braces (diagonals of the grid, second
//           neighbours of the triangular lattice and of the ring), then, while
//           the rigidity matrix has rank below that of the complete framework
//           (2N-3 unless all points are collinear), the edge that raises the
//           rank with the least-connected endpoints (shortest first).
//           A line cannot be infinitesimally rigid; its braces (second
//           neighbours at exactly 2 spacings) force each triple straight.
//           Finally, except for the line, every member is bound to the
//           leader at its point's distance, so that every vehicle feels the
//           goal (eq. 21).
// Throws std::invalid_argument as shape_points does, with the member count.
Formation make_shape(const std::string& name, const std::vector<VehicleId>& members, VehicleId leader,
                     const ShapeOptions& options = {});

// The same formation with its shape's points dealt to the members by where
// they are now (assign_shape_points, core/slot_assignment.hpp): the leader
// keeps the leader's point, every edge keeps its two points and its distance,
// and the members move between points so that the sum of squared distances
// from each vehicle to its point (shape turned, mirrored and moved to suit)
// is least. The formation is returned unchanged when it has no layout (it was
// not made from a shape) or a member has no position.
Formation assign_to_positions(const Formation& formation, const std::vector<std::pair<VehicleId, Vec2>>& positions);

}  // namespace swarm
