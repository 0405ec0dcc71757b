#pragma once
// Whether a formation's desired distances can be met by points in the plane,
// and if not, which distance fails. Used by validate_formation (core/formation.hpp).
#include <string>

#include "core/formation.hpp"

namespace swarm {

struct RealisabilityReport {
  bool realisable = false;
  double residual = 0;        // m: RMS distance error of the best planar embedding found
  std::string problem;        // which constraint fails (empty when realisable)
};

// Can the formation's distances be met by points in the plane (within
// `tolerance` m)? The vehicles are the members plus any vehicle an edge names.
// Dense sets (every pair constrained): classical multidimensional scaling (the
// two largest eigenvalues of the Gram matrix give the start layout; a third
// eigenvalue that is not ~0 means the distances need more dimensions).
// Sparse sets: stress minimisation (SMACOF, then Levenberg-Marquardt) from a
// multidimensional-scaling start on shortest-path distances and from several
// seeded random starts. Both: realisable iff the best residual <= tolerance.
// When not realisable, `problem` names the distance that fails: one longer
// than a path through other constrained pairs (the triangle inequality when
// the path has two legs), otherwise the distance with the largest error in the
// best layout found. A self pair, a non-finite or negative distance, or one
// pair given two different distances is reported as the problem too.
// Deterministic: the random starts use fixed seeds.
RealisabilityReport check_planar_realisability(const Formation& formation, double tolerance = 1e-3);

}  // namespace swarm
