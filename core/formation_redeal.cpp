#include "core/formation_redeal.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "core/constants.hpp"
#include "core/formation_shapes.hpp"

namespace swarm {

double max_pair_error(const Formation& f, const std::vector<std::pair<VehicleId, Vec2>>& positions) {
  std::map<VehicleId, Vec2> at(positions.begin(), positions.end());
  double worst = 0.0;
  for (const auto& e : f.edges) {
    const auto i = at.find(e.id_i), j = at.find(e.id_j);
    if (i == at.end() || j == at.end()) return 0.0;
    worst = std::max(worst, std::abs(e.distance - (i->second - j->second).norm()));
  }
  return worst;
}

void RedealWatch::restart(double time) {
  best_error_ = -1.0;
  best_since_ = time;
  next_check_ = time;
}

std::optional<Formation> RedealWatch::update(double time, const Formation& f,
                                             const std::vector<std::pair<VehicleId, Vec2>>& positions) {
  if (!due(time) || f.layout.size() != f.members.size() || f.members.size() < 3) return std::nullopt;
  next_check_ = time + params_.check_period_s;
  const double error = max_pair_error(f, positions);
  if (best_error_ < 0.0 || error < best_error_ * (1.0 - params_.progress)) {
    best_error_ = error;
    best_since_ = time;
    return std::nullopt;
  }
  if (error < params_.min_error_m || time - best_since_ + kTimeEpsilon_s < params_.stall_s) return std::nullopt;
  // Stalled: deal the points from here, if that is clearly better.
  Formation next = assign_to_positions(f, positions);
  const double next_error = max_pair_error(next, positions);
  best_error_ = std::min(error, next_error);
  best_since_ = time;  // judge the next stall from now, whichever way this goes
  if (next_error <= error * (1.0 - params_.min_gain)) {
    ++redeals_;
    return next;
  }
  // No better deal: the arrangement is not a permutation of the shape but a
  // realisation of a sparse edge set that folds part of it over (a vehicle
  // mirrored across the line through two of its neighbours meets both
  // distances). Binding every pair at the layout's distances removes such
  // folds; the degree normalisation keeps the denser graph stable.
  const std::size_t n = f.members.size();
  if (!params_.densify || f.edges.size() >= n * (n - 1) / 2) return std::nullopt;
  Formation dense = f;
  dense.edges.clear();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      dense.edges.push_back({f.members[i], f.members[j], (f.layout[i] - f.layout[j]).norm()});
  ++densified_;
  return dense;
}

}  // namespace swarm
