#include "core/formation_metrics.hpp"

#include <algorithm>
#include <cmath>

#include "core/constants.hpp"
#include "core/spatial_grid.hpp"

namespace swarm {

FormationMetrics compute_metrics(const std::map<VehicleId, Eigen::Vector3d>& positions, const Formation& formation,
                                 const std::optional<Vec2>& goal, const std::vector<Obstacle>& obstacles) {
  FormationMetrics m;
  double sum_sq = 0;
  for (const auto& e : formation.edges) {
    const auto a = positions.find(e.id_i);
    const auto b = positions.find(e.id_j);
    if (a == positions.end() || b == positions.end()) {
      m.complete = false;
      continue;
    }
    PairMetric p{e.id_i, e.id_j, e.distance, (a->second.head<2>() - b->second.head<2>()).norm(), 0};
    p.error = p.desired - p.distance;
    m.max_error = std::max(m.max_error, std::abs(p.error));
    sum_sq += p.error * p.error;
    m.pairs.push_back(p);
  }
  if (!m.pairs.empty()) m.rms_error = std::sqrt(sum_sq / static_cast<double>(m.pairs.size()));
  if (goal) {
    const auto leader = positions.find(formation.leader);
    if (leader != positions.end()) m.goal_error = (leader->second.head<2>() - *goal).norm();
    else m.complete = false;
  }
  std::vector<Eigen::Vector3d> points;
  points.reserve(positions.size());
  for (const auto& [id, p] : positions) points.push_back(p);
  m.min_separation = min_pair_distance(points);  // over all pairs, through a grid
  for (const auto& [id, p] : positions)
    for (const auto& o : obstacles) m.min_obstacle_clearance = std::min(m.min_obstacle_clearance, obstacle_clearance(p.head<2>(), o));
  return m;
}

void SettleTracker::update(double time, double max_error) {
  if (last_exceeded.size() != thresholds.size())
    last_exceeded.assign(thresholds.size(), std::numeric_limits<double>::quiet_NaN());
  if (std::isnan(first_time)) first_time = time;
  latest_time = time;
  for (std::size_t i = 0; i < thresholds.size(); ++i)
    if (max_error > thresholds[i]) last_exceeded[i] = time;
}

double SettleTracker::settle_time(std::size_t i) const {
  if (i >= last_exceeded.size() || last_exceeded[i] == latest_time) return std::numeric_limits<double>::quiet_NaN();
  return std::isnan(last_exceeded[i]) ? first_time : last_exceeded[i];
}

}  // namespace swarm

namespace swarm {

bool ConvergenceDetector::update(double time, const FormationMetrics& m) {
  const bool within =
      m.complete && m.max_error <= tolerance && (std::isnan(m.goal_error) || m.goal_error <= tolerance);
  if (!within) {
    within_since = std::numeric_limits<double>::quiet_NaN();
    return false;
  }
  if (std::isnan(within_since)) within_since = time;
  return time - within_since >= hold - kTimeEpsilon_s;
}

}  // namespace swarm

namespace swarm {

bool RunStatistics::update(double time, const FormationMetrics& metrics) {
  ++sample_count;
  settle.update(time, metrics.max_error);
  min_separation = std::min(min_separation, metrics.min_separation);
  min_obstacle_clearance = std::min(min_obstacle_clearance, metrics.min_obstacle_clearance);
  final_metrics = metrics;
  const bool now = detector.update(time, metrics);
  if (now && !settled) {
    ++times_settled;
    settled_at = time;
    if (std::isnan(first_settled_at)) first_settled_at = time;
  }
  settled = now;
  return now;
}

}  // namespace swarm
