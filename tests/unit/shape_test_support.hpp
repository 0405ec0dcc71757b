#pragma once
// What the formation-shape tests share: the vehicle counts every generated
// shape is checked at, the smallest count a shape is defined for, ids, and a
// formation from a list of edges.
#include <cstddef>
#include <numeric>
#include <string>
#include <vector>

#include "core/formation.hpp"

namespace swarm::shape_test {

inline const std::vector<std::size_t> kCounts{2, 3, 4, 5, 6, 7, 9, 10, 12, 16, 19, 25, 37};

inline std::size_t min_count(const std::string& shape) { return (shape == "ring" || shape == "delta") ? 3 : 2; }

// n consecutive vehicle ids from `first`.
inline std::vector<VehicleId> ids(std::size_t n, VehicleId first = 1) {
  std::vector<VehicleId> v(n);
  std::iota(v.begin(), v.end(), first);
  return v;
}

// A formation of `members` (the first one leads) with exactly these edges.
inline Formation from_distances(const std::vector<VehicleId>& members, const std::vector<FormationEdge>& edges) {
  Formation f;
  f.members = members;
  f.leader = members.front();
  f.edges = edges;
  return f;
}

}  // namespace swarm::shape_test
