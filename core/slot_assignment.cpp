#include "core/slot_assignment.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>

#include "core/constants.hpp"

namespace swarm {
namespace {

constexpr int kRotationSteps = 12;      // 30-degree grid (both mirror images) before the refinement
constexpr int kRefinementRounds = 20;   // alternations; converges in 2-4 in practice

Vec2 placed(const Vec2& centred_point, double rotation, bool mirrored) {
  const Vec2 q(centred_point.x(), mirrored ? -centred_point.y() : centred_point.y());
  return Eigen::Rotation2Dd(rotation) * q;
}

}  // namespace

std::vector<std::size_t> min_cost_assignment(const std::vector<std::vector<double>>& cost) {
  const std::size_t n = cost.size();
  for (const auto& row : cost) {
    if (row.size() != n) throw std::invalid_argument("min_cost_assignment: the cost matrix is not square");
    for (double c : row)
      if (!std::isfinite(c)) throw std::invalid_argument("min_cost_assignment: a cost is not finite");
  }
  // Rows are added one at a time; each addition grows a shortest augmenting
  // path (Dijkstra on reduced costs) from the new row to a free column. Index
  // 0 is a virtual column that holds the row being added.
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> row_potential(n + 1, 0.0), column_potential(n + 1, 0.0);
  std::vector<std::size_t> row_of_column(n + 1, 0), previous_column(n + 1, 0);
  for (std::size_t new_row = 1; new_row <= n; ++new_row) {
    row_of_column[0] = new_row;
    std::size_t column = 0;
    std::vector<double> slack(n + 1, inf);
    std::vector<bool> in_tree(n + 1, false);
    do {
      in_tree[column] = true;
      const std::size_t row = row_of_column[column];
      double step = inf;
      std::size_t next = 0;
      for (std::size_t c = 1; c <= n; ++c) {
        if (in_tree[c]) continue;
        const double reduced = cost[row - 1][c - 1] - row_potential[row] - column_potential[c];
        if (reduced < slack[c]) {
          slack[c] = reduced;
          previous_column[c] = column;
        }
        if (slack[c] < step) {
          step = slack[c];
          next = c;
        }
      }
      for (std::size_t c = 0; c <= n; ++c) {
        if (in_tree[c]) {
          row_potential[row_of_column[c]] += step;
          column_potential[c] -= step;
        } else {
          slack[c] -= step;
        }
      }
      column = next;
    } while (row_of_column[column] != 0);
    while (column != 0) {  // flip the path's matched and unmatched edges
      const std::size_t previous = previous_column[column];
      row_of_column[column] = row_of_column[previous];
      column = previous;
    }
  }
  std::vector<std::size_t> column_of(n);
  for (std::size_t c = 1; c <= n; ++c) column_of[row_of_column[c] - 1] = c - 1;
  return column_of;
}

SlotAssignment assign_shape_points(const std::vector<Vec2>& points, const std::vector<Vec2>& positions,
                                   std::size_t leader_index) {
  const std::size_t n = points.size();
  if (positions.size() != n)
    throw std::invalid_argument("assign_shape_points: " + std::to_string(n) + " points for " +
                                std::to_string(positions.size()) + " positions");
  if (leader_index >= n) throw std::invalid_argument("assign_shape_points: leader index out of range");

  Vec2 point_centroid = Vec2::Zero(), position_centroid = Vec2::Zero();
  for (std::size_t k = 0; k < n; ++k) {
    point_centroid += points[k];
    position_centroid += positions[k];
  }
  point_centroid /= static_cast<double>(n);
  position_centroid /= static_cast<double>(n);
  std::vector<Vec2> centred_points(n), centred_positions(n);
  for (std::size_t k = 0; k < n; ++k) {
    centred_points[k] = points[k] - point_centroid;
    centred_positions[k] = positions[k] - position_centroid;
  }

  // The best matching for one placement: the leader on point 0, the others by
  // minimum-cost assignment over points 1..n-1.
  std::vector<std::size_t> others;  // member index of each matrix row
  for (std::size_t m = 0; m < n; ++m)
    if (m != leader_index) others.push_back(m);
  auto match = [&](double rotation, bool mirrored) {
    SlotAssignment a;
    a.rotation = rotation;
    a.mirrored = mirrored;
    a.point_of.assign(n, 0);
    std::vector<Vec2> at(n);
    for (std::size_t j = 0; j < n; ++j) at[j] = placed(centred_points[j], rotation, mirrored);
    a.cost = (at[0] - centred_positions[leader_index]).squaredNorm();
    if (n == 1) return a;
    std::vector<std::vector<double>> cost(n - 1, std::vector<double>(n - 1));
    for (std::size_t r = 0; r + 1 < n; ++r)
      for (std::size_t j = 1; j < n; ++j) cost[r][j - 1] = (at[j] - centred_positions[others[r]]).squaredNorm();
    const auto column_of = min_cost_assignment(cost);
    for (std::size_t r = 0; r + 1 < n; ++r) {
      a.point_of[others[r]] = column_of[r] + 1;
      a.cost += cost[r][column_of[r]];
    }
    return a;
  };

  SlotAssignment best = match(0.0, false);
  for (int mirror = 0; mirror < 2; ++mirror)
    for (int step = 0; step < kRotationSteps; ++step) {
      const SlotAssignment candidate = match(2 * kPi * step / kRotationSteps, mirror == 1);
      if (candidate.cost < best.cost) best = candidate;
    }

  // Refinement: for a fixed matching the best rotation is the 2-D Procrustes
  // angle atan2(sum q x x, sum q . x) over the (mirrored) centred points q.
  for (int round = 0; round < kRefinementRounds; ++round) {
    double dot = 0, cross = 0;
    for (std::size_t m = 0; m < n; ++m) {
      const Vec2 q = placed(centred_points[best.point_of[m]], 0.0, best.mirrored);
      dot += q.dot(centred_positions[m]);
      cross += q.x() * centred_positions[m].y() - q.y() * centred_positions[m].x();
    }
    const SlotAssignment candidate = match(std::atan2(cross, dot), best.mirrored);
    if (!(candidate.cost < best.cost - 1e-12)) break;
    best = candidate;
  }
  return best;
}

}  // namespace swarm
