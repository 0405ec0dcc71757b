#include "core/spatial_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace swarm {
namespace {

// Cell indices stay within +-2^30 so that a cell packs into 64 bits; a point
// farther out is kept aside (a candidate of every query).
constexpr double kMaxCell = 1073741824.0;  // 2^30
constexpr std::int64_t kCellOffset = 1073741824;

// Rounding in centre - radius and centre + radius is a few ulps of
// |centre| + radius; this relative margin is far above it.
constexpr double kRelativeMargin = 1e-9;

bool binnable(double coordinate, double cell_size) { return std::abs(coordinate / cell_size) < kMaxCell; }

std::int64_t clamped_cell(double coordinate, double cell_size) {
  const double q = std::floor(coordinate / cell_size);
  return static_cast<std::int64_t>(std::clamp(q, -kMaxCell, kMaxCell));
}

}  // namespace

PlanarGrid::PlanarGrid(double cell_size) : cell_size_(cell_size) {
  if (!(std::isfinite(cell_size) && cell_size > 0.0))
    throw std::invalid_argument("PlanarGrid: the cell size must be finite and > 0 (got " + std::to_string(cell_size) + ")");
}

std::uint64_t PlanarGrid::key(std::int64_t ix, std::int64_t iy) {
  return (static_cast<std::uint64_t>(ix + kCellOffset) << 32) | static_cast<std::uint64_t>(iy + kCellOffset);
}

void PlanarGrid::rebuild(const std::vector<Eigen::Vector2d>& points) {
  if (points.size() > std::numeric_limits<std::uint32_t>::max())
    throw std::invalid_argument("PlanarGrid: more than 2^32 - 1 points");
  point_count_ = points.size();
  unbinned_.clear();
  std::vector<std::pair<std::uint64_t, std::uint32_t>> binned;
  binned.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector2d& p = points[i];
    const auto index = static_cast<std::uint32_t>(i);
    if (binnable(p.x(), cell_size_) && binnable(p.y(), cell_size_))
      binned.emplace_back(key(clamped_cell(p.x(), cell_size_), clamped_cell(p.y(), cell_size_)), index);
    else
      unbinned_.push_back(index);
  }
  std::sort(binned.begin(), binned.end());  // by cell, then by index
  order_.resize(binned.size());
  cells_.clear();
  cells_.reserve(binned.size());
  for (std::size_t i = 0; i < binned.size();) {
    std::size_t end = i;
    while (end < binned.size() && binned[end].first == binned[i].first) {
      order_[end] = binned[end].second;
      ++end;
    }
    cells_.emplace(binned[i].first, std::make_pair(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(end)));
    i = end;
  }
}

void PlanarGrid::append_all(std::vector<std::size_t>& out) const {
  for (std::size_t i = 0; i < point_count_; ++i) out.push_back(i);
}

void PlanarGrid::candidates(const Eigen::Vector2d& centre, double radius, std::vector<std::size_t>& out) const {
  if (point_count_ == 0) return;
  if (!(std::isfinite(centre.x()) && std::isfinite(centre.y()) && std::isfinite(radius))) {
    append_all(out);
    return;
  }
  radius = std::max(radius, 0.0);
  const double reach_x = radius + kRelativeMargin * (std::abs(centre.x()) + radius);
  const double reach_y = radius + kRelativeMargin * (std::abs(centre.y()) + radius);
  const std::int64_t x_lo = clamped_cell(centre.x() - reach_x, cell_size_), x_hi = clamped_cell(centre.x() + reach_x, cell_size_);
  const std::int64_t y_lo = clamped_cell(centre.y() - reach_y, cell_size_), y_hi = clamped_cell(centre.y() + reach_y, cell_size_);
  // More cells to look up than the grid holds points: every point is cheaper.
  if (static_cast<double>(x_hi - x_lo + 1) * static_cast<double>(y_hi - y_lo + 1) > static_cast<double>(point_count_)) {
    append_all(out);
    return;
  }
  const std::size_t first = out.size();
  for (std::int64_t ix = x_lo; ix <= x_hi; ++ix)
    for (std::int64_t iy = y_lo; iy <= y_hi; ++iy) {
      const auto cell = cells_.find(key(ix, iy));
      if (cell == cells_.end()) continue;
      out.insert(out.end(), order_.begin() + cell->second.first, order_.begin() + cell->second.second);
    }
  out.insert(out.end(), unbinned_.begin(), unbinned_.end());
  std::sort(out.begin() + static_cast<std::ptrdiff_t>(first), out.end());
}

double min_pair_distance(const std::vector<Eigen::Vector3d>& points) {
  double best = std::numeric_limits<double>::infinity();
  if (points.size() < 2) return best;
  std::vector<Eigen::Vector2d> planar;
  planar.reserve(points.size());
  double x_min = std::numeric_limits<double>::infinity(), x_max = -x_min, y_min = x_min, y_max = -x_min;
  std::size_t finite = 0;
  for (const Eigen::Vector3d& p : points) {
    planar.emplace_back(p.x(), p.y());
    if (!std::isfinite(p.x()) || !std::isfinite(p.y())) continue;
    ++finite;
    x_min = std::min(x_min, p.x());
    x_max = std::max(x_max, p.x());
    y_min = std::min(y_min, p.y());
    y_max = std::max(y_max, p.y());
  }
  const double extent = finite > 0 ? std::max(x_max - x_min, y_max - y_min) : 0.0;
  // First guess: the mean spacing (over the area, or along a row); the
  // closest pair is rarely farther apart than that.
  double cell = 1.0;
  if (finite > 1) {
    const double n = static_cast<double>(finite);
    cell = std::max(std::sqrt((x_max - x_min) * (y_max - y_min) / n), extent / n);
  }
  if (!(std::isfinite(cell) && cell > 0.0)) cell = 1.0;
  cell = std::min(cell, 1e300);
  std::vector<std::size_t> near;
  // Every pair whose planar distance is within `cell` is a candidate, so once
  // the best is within `cell` (or `cell` spans every point) it is the minimum.
  // Otherwise the closest pair is farther apart than `cell`: grow it.
  for (int round = 0;; ++round) {
    const double reach = round < 64 ? cell : std::numeric_limits<double>::infinity();  // last resort: every pair
    PlanarGrid grid(cell);
    grid.rebuild(planar);
    best = std::numeric_limits<double>::infinity();
    for (std::size_t a = 0; a < points.size(); ++a) {
      near.clear();
      grid.candidates(planar[a], reach, near);
      for (std::size_t b : near)
        if (b > a) best = std::min(best, (points[a] - points[b]).norm());
    }
    if (best <= reach || reach >= extent) return best;
    cell = std::isfinite(best) ? std::min(std::max(best, 2.0 * cell), 1e300) : std::min(2.0 * cell, 1e300);
  }
}

}  // namespace swarm
