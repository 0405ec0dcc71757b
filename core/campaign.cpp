#include "core/campaign.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <utility>

#include <yaml-cpp/yaml.h>

#include "core/formation_shapes.hpp"
#include "core/inprocess_run.hpp"

namespace swarm {
namespace {

struct Circle {
  Vec2 centre;
  double radius;
};

double uniform(std::mt19937_64& rng, double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }
std::size_t pick(std::mt19937_64& rng, std::size_t lo, std::size_t hi) {
  return std::uniform_int_distribution<std::size_t>(lo, hi)(rng);
}

void emit_xy(YAML::Emitter& out, const Vec2& p) {
  out << YAML::Flow << YAML::BeginMap << YAML::Key << "x" << YAML::Value << p.x() << YAML::Key << "y" << YAML::Value
      << p.y() << YAML::EndMap;
}

// Radius of the shape around its leader's point (its extent once formed).
double shape_extent(const std::string& shape, std::size_t n, double spacing) {
  double r = 0;
  for (const Vec2& p : shape_points(shape, n, spacing)) r = std::max(r, p.norm());
  return r;
}

}  // namespace

MissionSpec make_mission(std::uint64_t seed, const CampaignRanges& ranges) {
  std::mt19937_64 rng(seed);
  MissionSpec m;
  m.seed = seed;
  const auto& shapes = shape_names();
  m.shape = shapes[pick(rng, 0, shapes.size() - 1)];
  m.vehicles = pick(rng, ranges.min_vehicles, ranges.max_vehicles);
  m.dense = pick(rng, 0, 1) == 0;  // drawn in every case, so a seed's other choices do not depend on the filter
  if (ranges.density != CampaignRanges::Density::kAny) m.dense = ranges.density == CampaignRanges::Density::kDense;
  m.spacing = std::round(uniform(rng, 1.5, 3.0) * 10) / 10;
  const double extent = shape_extent(m.shape, m.vehicles, m.spacing);

  // Starts: scattered on a pad around the origin, >= 1 m apart.
  const double pad = m.spacing * std::ceil(std::sqrt(static_cast<double>(m.vehicles))) * 1.4;
  std::vector<Vec2> starts;
  while (starts.size() < m.vehicles) {
    const Vec2 p(uniform(rng, -pad / 2, pad / 2), uniform(rng, -pad / 2, pad / 2));
    if (std::all_of(starts.begin(), starts.end(), [&](const Vec2& q) { return (p - q).norm() >= 1.0; })) starts.push_back(p);
  }
  // Goal: 10-16 m beyond the pad's edge in a random direction.
  const double heading = uniform(rng, -M_PI, M_PI);
  const Vec2 dir(std::cos(heading), std::sin(heading));
  Vec2 goal = (pad / 2 + uniform(rng, 10, 16)) * dir;

  // Obstacles across the path, clear of the starts, of the goal's formation
  // area and of each other.
  std::vector<Circle> obstacles;
  const std::size_t wanted = pick(rng, 0, ranges.max_obstacles);
  const Vec2 side(-dir.y(), dir.x());
  for (int attempt = 0; attempt < 200 && obstacles.size() < wanted; ++attempt) {
    const Circle c{goal * uniform(rng, 0.3, 0.7) + side * uniform(rng, -1.0, 1.0) * m.spacing,
                   std::round(uniform(rng, 0.3, 1.0) * 100) / 100};
    const bool clear_of_starts = std::all_of(starts.begin(), starts.end(), [&](const Vec2& s) { return (s - c.centre).norm() > c.radius + 1.0; });
    const bool clear_of_goal = (goal - c.centre).norm() > c.radius + extent + 2.0;
    const bool clear_of_others = std::all_of(obstacles.begin(), obstacles.end(), [&](const Circle& o) {
      return (o.centre - c.centre).norm() > o.radius + c.radius + 1.5;
    });
    if (clear_of_starts && clear_of_goal && clear_of_others) obstacles.push_back(c);
  }
  m.obstacles = obstacles.size();

  // Timeline: 0-2 goal changes and maybe one formation change.
  struct Change {
    double at;
    int kind;  // 0 goal, 1 formation
    Vec2 goal;
    std::string shape;
  };
  std::vector<Change> changes;
  m.goal_changes = pick(rng, 0, ranges.max_goal_changes);
  Vec2 last_goal = goal;
  for (std::size_t g = 0; g < m.goal_changes; ++g) {
    for (int attempt = 0; attempt < 100; ++attempt) {
      const double a = uniform(rng, -M_PI, M_PI);
      const Vec2 next = last_goal + uniform(rng, 6, 12) * Vec2(std::cos(a), std::sin(a));
      const bool clear = std::all_of(obstacles.begin(), obstacles.end(), [&](const Circle& o) {
        return (next - o.centre).norm() > o.radius + extent + 2.0;
      });
      if (clear && next.norm() < 40) {
        changes.push_back({std::round(uniform(rng, 20, 80)), 0, next, ""});
        last_goal = next;
        break;
      }
    }
  }
  m.goal_changes = changes.size();
  if (pick(rng, 0, 1) == 1) {
    std::string next = m.shape;
    while (next == m.shape) next = shapes[pick(rng, 0, shapes.size() - 1)];
    changes.push_back({std::round(uniform(rng, 30, 90)), 1, Vec2::Zero(), next});
    m.formation_change = true;
  }
  std::stable_sort(changes.begin(), changes.end(), [](const Change& a, const Change& b) { return a.at < b.at; });
  m.last_change_s = changes.empty() ? 0.0 : changes.back().at;
  m.duration_s = m.last_change_s + 150.0 + 4.0 * static_cast<double>(m.vehicles);

  YAML::Emitter out;
  // Every number written is rounded to mm or a decimal step; 15 significant
  // digits give back the same double and read as the value ("-4.263", not
  // yaml-cpp's default 17 digits "-4.2629999999999999").
  out.SetDoublePrecision(15);
  out << YAML::BeginMap;
  out << YAML::Key << "name" << YAML::Value << "campaign_" + std::to_string(seed);
  out << YAML::Key << "description" << YAML::Value
      << "safety campaign mission, seed " + std::to_string(seed) + ": " + std::to_string(m.vehicles) + " vehicles, " +
             (m.dense ? "dense " : "sparse ") + m.shape;
  out << YAML::Key << "world" << YAML::Value << YAML::BeginMap << YAML::Key << "limits" << YAML::Value << YAML::Flow
      << YAML::BeginMap << YAML::Key << "x" << YAML::Value << YAML::Flow << std::vector<double>{-60, 60} << YAML::Key
      << "y" << YAML::Value << YAML::Flow << std::vector<double>{-60, 60} << YAML::Key << "z" << YAML::Value
      << YAML::Flow << std::vector<double>{0, 20} << YAML::EndMap << YAML::EndMap;
  out << YAML::Key << "vehicles" << YAML::Value << YAML::BeginSeq;
  for (std::size_t i = 0; i < starts.size(); ++i)
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "id" << YAML::Value << i + 1 << YAML::Key << "position"
        << YAML::Value << YAML::Flow
        << std::vector<double>{std::round(starts[i].x() * 1000) / 1000, std::round(starts[i].y() * 1000) / 1000, 0.0}
        << YAML::EndMap;
  out << YAML::EndSeq;
  auto emit_formation = [&](const std::string& shape) {
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "name" << YAML::Value << shape << YAML::Key << "leader"
        << YAML::Value << 1 << YAML::Key << "shape" << YAML::Value << shape << YAML::Key << "spacing" << YAML::Value
        << m.spacing << YAML::Key << "density" << YAML::Value << (m.dense ? "dense" : "sparse") << YAML::EndMap;
  };
  out << YAML::Key << "formation" << YAML::Value;
  emit_formation(m.shape);
  out << YAML::Key << "goal" << YAML::Value;
  emit_xy(out, Vec2(std::round(goal.x() * 1000) / 1000, std::round(goal.y() * 1000) / 1000));
  out << YAML::Key << "obstacles" << YAML::Value << YAML::BeginSeq;
  for (std::size_t i = 0; i < obstacles.size(); ++i)
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "id" << YAML::Value << i + 1 << YAML::Key << "x" << YAML::Value
        << std::round(obstacles[i].centre.x() * 1000) / 1000 << YAML::Key << "y" << YAML::Value
        << std::round(obstacles[i].centre.y() * 1000) / 1000 << YAML::Key << "radius" << YAML::Value
        << obstacles[i].radius << YAML::EndMap;
  out << YAML::EndSeq;
  if (!changes.empty()) {
    out << YAML::Key << "timeline" << YAML::Value << YAML::BeginSeq;
    for (const Change& c : changes) {
      out << YAML::BeginMap << YAML::Key << "at" << YAML::Value << c.at;
      if (c.kind == 0) {
        out << YAML::Key << "goal" << YAML::Value;
        emit_xy(out, Vec2(std::round(c.goal.x() * 1000) / 1000, std::round(c.goal.y() * 1000) / 1000));
      } else {
        out << YAML::Key << "formation" << YAML::Value;
        emit_formation(c.shape);
      }
      out << YAML::EndMap;
    }
    out << YAML::EndSeq;
  }
  out << YAML::Key << "run" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "duration_s" << YAML::Value
      << m.duration_s << YAML::EndMap;
  out << YAML::EndMap;
  m.yaml = std::string(out.c_str()) + "\n";
  return m;
}

MissionSpec with_law(MissionSpec mission, const std::string& law) {
  if (law == "paper") return mission;
  if (law != "flocking") throw std::invalid_argument("unknown law '" + law + "' (paper or flocking)");
  // The emitted YAML is a block mapping with no controller key: one more top-level key.
  YAML::Emitter out;
  out.SetDoublePrecision(15);
  out << YAML::BeginMap << YAML::Key << "controller" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key
      << "law" << YAML::Value << "flocking" << YAML::Key << "flocking" << YAML::Value << YAML::Flow << YAML::BeginMap
      << YAML::Key << "lattice_distance_m" << YAML::Value << mission.spacing << YAML::EndMap << YAML::EndMap
      << YAML::EndMap;
  mission.yaml += std::string(out.c_str()) + "\n";
  return mission;
}

namespace {

// The scenario's law, measured on the way: the commands' effort and the
// largest planar speed of the vehicles it saw this tick.
class MeasuredLaw final : public ControlLaw {
 public:
  MeasuredLaw(const ControllerConfig& config, double tick_s) : law_(make_law(config)), tick_s_(tick_s) {}
  AgentCycleResult compute(const AgentView& view) const override {
    AgentCycleResult r = law_->compute(view);
    if (!r.self_found) return r;
    effort_ += (r.command.tau_theta * r.command.tau_theta + r.command.tau_phi * r.command.tau_phi) * tick_s_;
    max_speed_ = std::max(max_speed_, find_snapshot(view.self, view.vehicles)->state.velocity.head<2>().norm());
    return r;
  }
  double take_max_speed() const { return std::exchange(max_speed_, 0.0); }
  double effort() const { return effort_; }

 private:
  const std::unique_ptr<const ControlLaw> law_;
  const double tick_s_;
  mutable double effort_ = 0, max_speed_ = 0;  // one run, one thread
};

}  // namespace

MissionOutcome fly_mission(const MissionSpec& mission) {
  const Scenario sc = parse_scenario(mission.yaml, "campaign_" + std::to_string(mission.seed));
  MissionOutcome o;
  o.seed = mission.seed;
  InProcessOptions opt;
  opt.record_every_ticks = 0;
  const MeasuredLaw law(sc.controller, sc.world.tick_period());
  opt.law = &law;
  double rest_since = -1;
  ConvergenceDetector detector{sc.run.settle_tolerance, sc.run.settle_hold_s};
  bool settled_now = false;
  double settled_since = -1;
  opt.on_tick = [&](double time, const FormationMetrics& metrics) {
    const double speed = law.take_max_speed();  // of the previous tick's states
    if (time + 1e-9 < mission.last_change_s) return;  // judge the last mission only
    if (speed >= kRestSpeed) rest_since = -1;
    else if (rest_since < 0) rest_since = time;
    settled_now = detector.update(time, metrics);
    if (!settled_now) settled_since = -1;
    else if (settled_since < 0) settled_since = detector.within_since;
  };
  const RunResult r = run_in_process(sc, opt);
  for (const auto& e : r.events) {
    if (e.kind == WorldEventKind::kCollisionVehicles) ++o.vehicle_collisions;
    if (e.kind == WorldEventKind::kCollisionObstacle) ++o.obstacle_entries;
    if (e.kind == WorldEventKind::kOutOfBounds) ++o.out_of_bounds;
  }
  o.min_separation = r.min_separation;
  o.min_obstacle_clearance = r.min_obstacle_clearance;
  o.settled = settled_now;
  o.settle_after_last_change_s = settled_now ? settled_since - mission.last_change_s : -1;
  o.final_max_error = r.final_metrics.max_error;
  o.final_goal_error = r.final_metrics.goal_error;
  const double end = r.final_vehicles.empty() ? 0.0 : static_cast<double>(r.ticks) * sc.world.tick_period();
  o.rest_after_last_change_s = rest_since >= 0 && end - rest_since >= sc.run.settle_hold_s ? rest_since - mission.last_change_s : -1;
  o.control_effort = law.effort() / static_cast<double>(std::max<std::size_t>(1, r.final_vehicles.size()));
  Vec2 centre = Vec2::Zero();
  for (const auto& v : r.final_vehicles) centre += v.state.position.head<2>();
  if (!r.final_vehicles.empty()) centre /= static_cast<double>(r.final_vehicles.size());
  o.final_centre_goal_error = r.final_mission.goal ? (centre - *r.final_mission.goal).norm() : NAN;
  return o;
}

}  // namespace swarm
