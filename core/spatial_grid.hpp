#pragma once
// A uniform planar grid (a spatial hash) over a set of points, rebuilt when
// they move: the neighbour searches of one tick (collisions, the safety
// layer's and the avoidance term's neighbours, the minimum separation) in
// O(N) for a swarm of bounded density instead of O(N^2) over all pairs.
// Pure; nothing outside the object is kept.
//
// A query returns candidates, never misses: every point within the radius
// (distance computed in double, as the callers compute it) and possibly
// others near it. Callers then apply their own exact test to each candidate in
// ascending index order, so a search through the grid decides exactly what the
// loop over all points decided.
#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace swarm {

class PlanarGrid {
 public:
  // cell_size: m, finite and > 0 (std::invalid_argument otherwise).
  explicit PlanarGrid(double cell_size);

  // Indexes `points` (index = position in the vector). Points with a
  // non-finite coordinate, or farther than about 2^30 cells from the origin,
  // are kept aside and are a candidate of every query.
  void rebuild(const std::vector<Eigen::Vector2d>& points);

  // Appends to `out`, in ascending order, the index of every point p with
  // |p - centre| <= radius, and of other points in the cells the disc's
  // bounding square touches (a margin of 1e-9 relative covers rounding). A
  // non-finite centre or radius, or a disc wider than the grid has points:
  // every index.
  void candidates(const Eigen::Vector2d& centre, double radius, std::vector<std::size_t>& out) const;

  double cell_size() const { return cell_size_; }
  std::size_t size() const { return point_count_; }

 private:
  static std::uint64_t key(std::int64_t ix, std::int64_t iy);
  void append_all(std::vector<std::size_t>& out) const;

  double cell_size_;
  std::size_t point_count_ = 0;
  std::vector<std::uint32_t> order_;  // point indices, sorted by (cell, index)
  std::unordered_map<std::uint64_t, std::pair<std::uint32_t, std::uint32_t>> cells_;  // key -> [begin, end) in order_
  std::vector<std::uint32_t> unbinned_;  // ascending
};

// The smallest 3-D distance |p_a - p_b| over all pairs a < b (infinity for
// fewer than two points; NaN distances are ignored, as std::min over all pairs
// ignores them). The same value as the loop over all pairs, found in O(N)
// through a planar grid for points of bounded density.
double min_pair_distance(const std::vector<Eigen::Vector3d>& points);

}  // namespace swarm
