#include "ground_station/dashboard_model.hpp"

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <set>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "core/constants.hpp"
#include "core/vehicle_mode.hpp"

namespace swarm {
namespace {

using nlohmann::json;

// Millimetres are plenty on a screen, and short numbers keep a 100-vehicle
// state near 40 kB; JSON has no NaN or infinity: null.
// "5", "-1.25": a coordinate in an event's text.
std::string short_number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}

json num(double v, double scale = 1e4) {
  if (!std::isfinite(v)) return nullptr;
  return std::round(v * scale) / scale;
}

json limits_json(const WorldLimits& l) {
  return {{"x_min", l.x_min}, {"x_max", l.x_max}, {"y_min", l.y_min}, {"y_max", l.y_max}, {"z_min", l.z_min}, {"z_max", l.z_max}};
}

json revisions_json(const MissionRevisions& r) {
  return {{"formation", r.formation}, {"goal", r.goal}, {"obstacles", r.obstacles}};
}

json obstacles_json(const std::vector<Obstacle>& obstacles) {
  json out = json::array();
  for (const auto& o : obstacles) out.push_back({{"id", o.id}, {"x", num(o.center.x())}, {"y", num(o.center.y())}, {"radius", num(o.radius)}});
  return out;
}

// The mission without its edges (those come with their errors in "errors").
json mission_summary(const Mission& m) {
  json goal = nullptr;
  if (m.goal) goal = {num(m.goal->x()), num(m.goal->y())};
  return {{"revisions", revisions_json(m.revisions)},
          {"goal", goal},
          {"obstacles", obstacles_json(m.obstacles)},
          {"formation", {{"name", m.formation.name}, {"leader", m.formation.leader}, {"members", m.formation.members},
                         {"edges", m.formation.edges.size()}}}};
}

}  // namespace

DashboardModel::DashboardModel(double settle_tolerance, std::size_t max_events)
    : settle_tolerance_(settle_tolerance), max_events_(max_events) {}

void DashboardModel::set_world(const WorldView& world) {
  std::lock_guard<std::mutex> lock(mutex_);
  world_ = world;
  world_known_ = true;
}

void DashboardModel::set_controls(bool enabled, const std::string& reason) {
  std::lock_guard<std::mutex> lock(mutex_);
  controls_enabled_ = enabled;
  controls_reason_ = reason;
}

void DashboardModel::set_mission(const Mission& mission, double wall_s) {
  std::string text;
  double t = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const MissionRevisions old = mission_.revisions;
    const bool first = !have_mission_;
    mission_ = mission;
    have_mission_ = true;
    if (!first && old == mission.revisions) return;
    const auto& r = mission.revisions;
    text = "formation '" + mission.formation.name + "' rev " + std::to_string(r.formation) + " (leader " +
           std::to_string(mission.formation.leader) + "), goal " +
           (mission.goal ? "(" + short_number(mission.goal->x()) + ", " + short_number(mission.goal->y()) + ")" : "none") +
           " rev " + std::to_string(r.goal) + ", " + std::to_string(mission.obstacles.size()) + " obstacles rev " +
           std::to_string(r.obstacles);
    t = sim_time_;
  }
  add_event(t, "mission", text, wall_s);
}

void DashboardModel::on_state(double sim_time, std::uint64_t tick, bool lockstep, double real_time_factor,
                              const std::vector<VehicleSnapshot>& vehicles, double wall_s) {
  std::map<VehicleId, Eigen::Vector3d> positions;
  for (const auto& v : vehicles) positions[v.id] = v.state.position;
  std::lock_guard<std::mutex> lock(mutex_);
  FormationMetrics metrics = compute_metrics(positions, mission_.formation, mission_.goal, mission_.obstacles);
  const bool same_pairs = std::equal(metrics.pairs.begin(), metrics.pairs.end(), metrics_.pairs.begin(), metrics_.pairs.end(),
                                     [](const auto& a, const auto& b) { return a.id_i == b.id_i && a.id_j == b.id_j; });
  if (!same_pairs) ++pairs_version_;
  metrics_ = std::move(metrics);
  // A restarted simulator starts its time again: so does the history.
  if (!history_.empty() && sim_time + kTimeEpsilon_s < history_.back().t) history_.clear();
  if (history_.empty() || sim_time >= history_.back().t + kHistoryStep_s - kTimeEpsilon_s) {
    history_.push_back({sim_time, metrics_.max_error, metrics_.rms_error, metrics_.min_separation});
    if (history_.size() > kHistoryPoints) history_.pop_front();
  }
  vehicles_ = vehicles;
  sim_time_ = sim_time;
  tick_ = tick;
  lockstep_ = lockstep;
  real_time_factor_ = real_time_factor;
  state_wall_s_ = wall_s;
  have_state_ = true;
  ++states_seen_;
}

void DashboardModel::on_status(VehicleId id, const AgentHealth& health) {
  std::lock_guard<std::mutex> lock(mutex_);
  health_[id] = health;
}

void DashboardModel::add_event(double sim_time, const std::string& kind, const std::string& text, double /*wall_s*/) {
  std::lock_guard<std::mutex> lock(mutex_);
  events_.push_back({next_seq_++, sim_time, kind, text});
  while (events_.size() > max_events_) events_.pop_front();
}

Mission DashboardModel::mission() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return mission_;
}

bool DashboardModel::has_state() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return have_state_;
}

double DashboardModel::sim_time() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return sim_time_;
}

std::string DashboardModel::state_json(double wall_s, const StateParts& parts) const {
  std::lock_guard<std::mutex> lock(mutex_);
  json vehicles = json::array();
  for (const auto& v : vehicles_) {
    const auto& s = v.state;
    json vehicle = {{"id", v.id},
                    {"position", {num(s.position.x()), num(s.position.y()), num(s.position.z())}},
                    {"yaw", num(s.euler.z())},
                    {"mode", to_string(v.mode)}};
    if (parts.velocity) vehicle["velocity"] = {num(s.velocity.x()), num(s.velocity.y()), num(s.velocity.z())};
    vehicles.push_back(std::move(vehicle));
  }
  json errors = {{"max", num(metrics_.max_error)}, {"rms", num(metrics_.rms_error)}, {"goal", num(metrics_.goal_error)},
                 {"min_separation", num(metrics_.min_separation)},
                 {"min_obstacle_clearance", num(metrics_.min_obstacle_clearance)},
                 {"complete", metrics_.complete}, {"settle_tolerance", settle_tolerance_}};
  if (!parts.pairs_sent) {
    json pairs = json::array();
    for (const auto& p : metrics_.pairs) pairs.push_back({p.id_i, p.id_j, num(p.desired), num(p.error)});
    errors["pairs"] = std::move(pairs);
  } else {
    std::vector<json> pair_errors;
    pair_errors.reserve(metrics_.pairs.size());
    for (const auto& p : metrics_.pairs) pair_errors.push_back(num(p.error));
    errors["pair_errors"] = std::move(pair_errors);
    if (*parts.pairs_sent != pairs_version_) {
      std::vector<VehicleId> ids;
      ids.reserve(2 * metrics_.pairs.size());
      for (const auto& p : metrics_.pairs) ids.insert(ids.end(), {p.id_i, p.id_j});
      errors["pair_ids"] = ids;
      *parts.pairs_sent = pairs_version_;
    }
  }
  json health = json::array();
  if (parts.health)
    for (const auto& [id, h] : health_) {
      health.push_back({{"id", id}, {"loop_period", num(h.loop_period, 1e6)}, {"state_age", num(h.state_age, 1e6)},
                        {"neighbours_lost", h.neighbours_lost}, {"rejects", h.rejects}, {"overruns", h.overruns},
                        {"failsafe_hold", h.failsafe_hold}, {"age", num(wall_s - h.received_wall_s, 1e3)}});
    }
  json out = {{"scenario", world_.scenario},
              {"world_known", world_known_},
              {"limits", limits_json(world_.limits)},
              {"connected", have_state_ && wall_s - state_wall_s_ < 2.0},
              {"time", have_state_ ? json(num(sim_time_, 1e6)) : json(nullptr)},
              {"tick", tick_},
              {"states_seen", states_seen_},
              {"clock", have_state_ ? (lockstep_ ? "lockstep" : "realtime") : ""},
              {"speed", num(real_time_factor_, 1e3)},
              {"vehicles", vehicles},
              {"errors", std::move(errors)},
              {"health", parts.health ? health : json(nullptr)},
              {"mission", have_mission_ ? mission_summary(mission_) : json(nullptr)},
              {"controls", {{"enabled", controls_enabled_}, {"reason", controls_reason_}}},
              {"last_event", next_seq_ - 1}};
  return out.dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string DashboardModel::events_json(std::uint64_t since) const {
  std::lock_guard<std::mutex> lock(mutex_);
  json events = json::array();
  for (const auto& e : events_)
    if (e.seq > since) events.push_back({{"seq", e.seq}, {"time", num(e.sim_time, 1e3)}, {"kind", e.kind}, {"text", e.text}});
  return json{{"events", events}, {"last_event", next_seq_ - 1}}.dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string DashboardModel::mission_json() const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!have_mission_) return json{{"mission", nullptr}}.dump(-1, ' ', false, json::error_handler_t::replace);
  json out = mission_summary(mission_);
  json edges = json::array();
  for (const auto& e : mission_.formation.edges) edges.push_back({e.id_i, e.id_j, num(e.distance)});
  out["formation"]["edges"] = edges;
  return out.dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string DashboardModel::history_json() const {
  std::lock_guard<std::mutex> lock(mutex_);
  json t = json::array(), max = json::array(), rms = json::array(), sep = json::array();
  for (const auto& h : history_) {
    t.push_back(num(h.t, 1e3));
    max.push_back(num(h.max_error));
    rms.push_back(num(h.rms_error));
    sep.push_back(num(h.min_separation));
  }
  return json{{"time", t}, {"max", max}, {"rms", rms}, {"min_separation", sep}, {"settle_tolerance", settle_tolerance_}}.dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string error_json(const std::string& message, const std::vector<std::string>& problems) {
  return json{{"error", message}, {"problems", problems}}.dump(-1, ' ', false, json::error_handler_t::replace);
}

}  // namespace swarm
