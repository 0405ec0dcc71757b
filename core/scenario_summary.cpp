#include <algorithm>
#include <sstream>

#include "core/scenario.hpp"

namespace swarm {
namespace {

// "1-3, 7, 9-12": runs of consecutive ids (`ids` sorted).
std::string id_ranges(const std::vector<VehicleId>& ids) {
  std::ostringstream s;
  for (std::size_t i = 0; i < ids.size();) {
    std::size_t j = i;
    while (j + 1 < ids.size() && ids[j + 1] == ids[j] + 1) ++j;
    s << (i ? ", " : "") << ids[i];
    if (j > i) s << "-" << ids[j];
    i = j + 1;
  }
  return s.str();
}

std::string describe_formation(const Formation& f) {
  std::ostringstream s;
  s << "'" << f.name << "', " << f.members.size() << " members, leader " << f.leader << ", " << f.edges.size()
    << " edges";
  if (!f.edges.empty()) {
    const auto [shortest, longest] = std::minmax_element(
        f.edges.begin(), f.edges.end(), [](const auto& a, const auto& b) { return a.distance < b.distance; });
    s << " of " << shortest->distance;
    if (longest->distance != shortest->distance) s << " to " << longest->distance;
    s << " m";
  }
  s << "; K " << f.gains.k << ", b " << f.gains.b << " m";
  return s.str();
}

}  // namespace

std::string scenario_summary(const Scenario& s) {
  constexpr std::size_t kListed = 6;  // obstacles and timeline entries shown, then "... N more"
  const WorldConfig& w = s.world;
  const ControllerConfig& c = s.controller;
  std::ostringstream out;
  out << s.source << ": valid scenario '" << s.name << "'\n";
  out << "  vehicles     " << s.vehicles.size() << " (ids " << id_ranges(s.vehicle_ids()) << ")\n";
  out << "  world        " << describe_planar_limits(w.limits) << ", z [" << w.limits.z_min << ", " << w.limits.z_max
      << "] m; physics " << w.physics_rate_hz << " Hz, states " << w.state_rate_hz << " Hz; collision below "
      << w.collision_distance << " m\n";
  out << "  formation    " << describe_formation(s.formation) << "\n";
  out << "  goal         ";
  if (s.goal) out << "(" << s.goal->x() << ", " << s.goal->y() << ")\n";
  else out << "none (the formation holds where it forms)\n";
  out << "  obstacles    " << (s.obstacles.empty() ? "none" : std::to_string(s.obstacles.size())) << "\n";
  for (std::size_t i = 0; i < s.obstacles.size() && i < kListed; ++i) {
    const Obstacle& o = s.obstacles[i];
    out << "               " << o.id << " at (" << o.center.x() << ", " << o.center.y() << ") r " << o.radius << " m\n";
  }
  if (s.obstacles.size() > kListed) out << "               ... " << s.obstacles.size() - kListed << " more\n";
  out << "  controller   altitude " << c.altitude_setpoint << " m; gains "
      << (c.gain_normalisation == GainNormalisation::kDegree ? "degree-normalised" : "as given (none)") << "; safety ";
  if (c.safety.enabled) out << "on (pairs kept " << c.safety.safe_distance << " m apart)";
  else out << "off";
  out << "; bending " << (c.bending.enabled ? "on" : "off") << "\n";
  const Disturbances& d = w.disturbances;
  out << "  disturbances ";
  if (!d.any()) out << "none\n";
  else
    out << "wind (" << d.wind_acceleration.x() << ", " << d.wind_acceleration.y() << ") m/s^2, gusts "
        << d.gust_stddev << " m/s^2, noise " << d.position_noise_stddev << " m / " << d.velocity_noise_stddev
        << " m/s, seed " << d.seed << "\n";
  out << "  timeline     " << (s.timeline.empty() ? "none" : std::to_string(s.timeline.size()) + " changes") << "\n";
  for (std::size_t i = 0; i < s.timeline.size() && i < kListed; ++i)
    out << "               at " << s.timeline[i].time << " s: " << describe(s.timeline[i]) << "\n";
  if (s.timeline.size() > kListed) out << "               ... " << s.timeline.size() - kListed << " more\n";
  out << "  run          " << s.run.duration_s << " s simulated at most; settled when every pair and the goal are within "
      << s.run.settle_tolerance << " m for " << s.run.settle_hold_s << " s\n";
  return out.str();
}

}  // namespace swarm
