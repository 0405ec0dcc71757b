#pragma once
// Named formation shapes: the desired distance set for N vehicles, and a check
// that a distance set is realisable in the plane.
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

// Planar points of the shape, in member order, leader (members[0] unless
// `leader` names another) at the first point. Throws std::invalid_argument
// for an unknown name or too few members.
std::vector<Vec2> shape_points(const std::string& name, std::size_t count, double spacing);

// Formation with edges from the shape's points. The leader keeps its value.
Formation make_shape(const std::string& name, const std::vector<VehicleId>& members, VehicleId leader,
                     const ShapeOptions& options = {});

struct RealisabilityReport {
  bool realisable = false;
  double residual = 0;        // m: RMS distance error of the best planar embedding found
  std::string problem;        // which constraint fails (empty when realisable)
};

// Can the formation's distances be met by points in the plane (within
// `tolerance` m)? Dense sets: classical multidimensional scaling (rank of the
// Gram matrix); sparse sets: stress minimisation from several starts.
RealisabilityReport check_planar_realisability(const Formation& formation, double tolerance = 1e-3);

}  // namespace swarm
