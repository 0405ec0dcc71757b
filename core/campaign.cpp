#include "core/campaign.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <utility>

#include <yaml-cpp/yaml.h>

#include "core/constants.hpp"
#include "core/formation_shapes.hpp"
#include "core/inprocess_run.hpp"

namespace swarm {
namespace {

double uniform(std::mt19937_64& rng, double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }
std::size_t pick(std::mt19937_64& rng, std::size_t lo, std::size_t hi) {
  return std::uniform_int_distribution<std::size_t>(lo, hi)(rng);
}

// Radius of the shape around its leader's point (its extent once formed).
double shape_extent(const std::string& shape, std::size_t n, double spacing) {
  double r = 0;
  for (const Vec2& p : shape_points(shape, n, spacing)) r = std::max(r, p.norm());
  return r;
}

// One timeline change of a mission.
struct Change {
  enum class Kind { kGoal, kFormation };
  double at;          // sim s
  Kind kind;
  Vec2 goal;          // kGoal
  std::string shape;  // kFormation
};

// What the seed draws beside MissionSpec's figures: the places and the timeline.
struct MissionLayout {
  std::vector<Vec2> starts;
  Vec2 goal = Vec2::Zero();
  std::vector<Obstacle> obstacles;
  std::vector<Change> changes;  // in time order
};

// The draws below are made in this order for every seed (a seed's mission
// is its sequence of draws): keep it, and keep each expression's form.

// Starts: scattered on a pad around the origin, >= 1 m apart; returns the pad's side.
double draw_starts(std::mt19937_64& rng, const MissionSpec& m, std::vector<Vec2>& starts) {
  const double pad = m.spacing * std::ceil(std::sqrt(static_cast<double>(m.vehicles))) * 1.4;
  while (starts.size() < m.vehicles) {
    const Vec2 p(uniform(rng, -pad / 2, pad / 2), uniform(rng, -pad / 2, pad / 2));
    if (std::all_of(starts.begin(), starts.end(), [&](const Vec2& q) { return (p - q).norm() >= 1.0; })) starts.push_back(p);
  }
  return pad;
}

// Obstacles across the path, clear of the starts, of the goal's formation
// area and of each other. `dir`: from the pad towards the goal.
void draw_obstacles(std::mt19937_64& rng, const CampaignRanges& ranges, const MissionSpec& m, double extent,
                    const Vec2& dir, MissionLayout& layout) {
  const std::size_t wanted = pick(rng, 0, ranges.max_obstacles);
  const Vec2 side(-dir.y(), dir.x());
  const Vec2& goal = layout.goal;
  for (int attempt = 0; attempt < 200 && layout.obstacles.size() < wanted; ++attempt) {
    Obstacle c;
    c.center = goal * uniform(rng, 0.3, 0.7) + side * uniform(rng, -1.0, 1.0) * m.spacing;
    c.radius = std::round(uniform(rng, 0.3, 1.0) * 100) / 100;
    const bool clear_of_starts = std::all_of(layout.starts.begin(), layout.starts.end(),
                                             [&](const Vec2& s) { return (s - c.center).norm() > c.radius + 1.0; });
    const bool clear_of_goal = (goal - c.center).norm() > c.radius + extent + 2.0;
    const bool clear_of_others = std::all_of(layout.obstacles.begin(), layout.obstacles.end(), [&](const Obstacle& o) {
      return (o.center - c.center).norm() > o.radius + c.radius + 1.5;
    });
    if (!(clear_of_starts && clear_of_goal && clear_of_others)) continue;
    c.id = static_cast<unsigned>(layout.obstacles.size() + 1);
    layout.obstacles.push_back(c);
  }
}

// Timeline: 0-2 goal changes, each clear of the obstacles, and maybe one formation change.
void draw_changes(std::mt19937_64& rng, const CampaignRanges& ranges, double extent, MissionSpec& m,
                  MissionLayout& layout) {
  const auto& shapes = shape_names();
  m.goal_changes = pick(rng, 0, ranges.max_goal_changes);
  Vec2 last_goal = layout.goal;
  for (std::size_t g = 0; g < m.goal_changes; ++g) {
    for (int attempt = 0; attempt < 100; ++attempt) {
      const double a = uniform(rng, -kPi, kPi);
      const Vec2 next = last_goal + uniform(rng, 6, 12) * Vec2(std::cos(a), std::sin(a));
      const bool clear = std::all_of(layout.obstacles.begin(), layout.obstacles.end(), [&](const Obstacle& o) {
        return (next - o.center).norm() > o.radius + extent + 2.0;
      });
      if (clear && next.norm() < 40) {
        layout.changes.push_back({std::round(uniform(rng, 20, 80)), Change::Kind::kGoal, next, ""});
        last_goal = next;
        break;
      }
    }
  }
  m.goal_changes = layout.changes.size();
  if (pick(rng, 0, 1) == 1) {
    std::string next = m.shape;
    while (next == m.shape) next = shapes[pick(rng, 0, shapes.size() - 1)];
    layout.changes.push_back({std::round(uniform(rng, 30, 90)), Change::Kind::kFormation, Vec2::Zero(), next});
    m.formation_change = true;
  }
  std::stable_sort(layout.changes.begin(), layout.changes.end(), [](const Change& a, const Change& b) { return a.at < b.at; });
}

// ------------------------------------------------------------ the YAML

double mm(double v) { return std::round(v * 1000) / 1000; }

void emit_xy(YAML::Emitter& out, const Vec2& p) {
  out << YAML::Flow << YAML::BeginMap << YAML::Key << "x" << YAML::Value << mm(p.x()) << YAML::Key << "y" << YAML::Value
      << mm(p.y()) << YAML::EndMap;
}

void emit_formation(YAML::Emitter& out, const MissionSpec& m, const std::string& shape) {
  out << YAML::Flow << YAML::BeginMap << YAML::Key << "name" << YAML::Value << shape << YAML::Key << "leader"
      << YAML::Value << 1 << YAML::Key << "shape" << YAML::Value << shape << YAML::Key << "spacing" << YAML::Value
      << m.spacing << YAML::Key << "density" << YAML::Value << (m.dense ? "dense" : "sparse") << YAML::EndMap;
}

void emit_world_and_vehicles(YAML::Emitter& out, const std::vector<Vec2>& starts) {
  out << YAML::Key << "world" << YAML::Value << YAML::BeginMap << YAML::Key << "limits" << YAML::Value << YAML::Flow
      << YAML::BeginMap << YAML::Key << "x" << YAML::Value << YAML::Flow << std::vector<double>{-60, 60} << YAML::Key
      << "y" << YAML::Value << YAML::Flow << std::vector<double>{-60, 60} << YAML::Key << "z" << YAML::Value
      << YAML::Flow << std::vector<double>{0, 20} << YAML::EndMap << YAML::EndMap;
  out << YAML::Key << "vehicles" << YAML::Value << YAML::BeginSeq;
  for (std::size_t i = 0; i < starts.size(); ++i)
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "id" << YAML::Value << i + 1 << YAML::Key << "position"
        << YAML::Value << YAML::Flow << std::vector<double>{mm(starts[i].x()), mm(starts[i].y()), 0.0} << YAML::EndMap;
  out << YAML::EndSeq;
}

void emit_obstacles(YAML::Emitter& out, const std::vector<Obstacle>& obstacles) {
  out << YAML::Key << "obstacles" << YAML::Value << YAML::BeginSeq;
  for (const Obstacle& o : obstacles)
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "id" << YAML::Value << o.id << YAML::Key << "x" << YAML::Value
        << mm(o.center.x()) << YAML::Key << "y" << YAML::Value << mm(o.center.y()) << YAML::Key << "radius"
        << YAML::Value << o.radius << YAML::EndMap;
  out << YAML::EndSeq;
}

void emit_timeline(YAML::Emitter& out, const MissionSpec& m, const std::vector<Change>& changes) {
  if (changes.empty()) return;
  out << YAML::Key << "timeline" << YAML::Value << YAML::BeginSeq;
  for (const Change& c : changes) {
    out << YAML::BeginMap << YAML::Key << "at" << YAML::Value << c.at;
    if (c.kind == Change::Kind::kGoal) {
      out << YAML::Key << "goal" << YAML::Value;
      emit_xy(out, c.goal);
    } else {
      out << YAML::Key << "formation" << YAML::Value;
      emit_formation(out, m, c.shape);
    }
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
}

std::string mission_yaml(const MissionSpec& m, const MissionLayout& layout) {
  YAML::Emitter out;
  // Every number written is rounded to mm or a decimal step; 15 significant
  // digits give back the same double and read as the value ("-4.263", not
  // yaml-cpp's default 17 digits "-4.2629999999999999").
  out.SetDoublePrecision(15);
  out << YAML::BeginMap;
  out << YAML::Key << "name" << YAML::Value << "campaign_" + std::to_string(m.seed);
  out << YAML::Key << "description" << YAML::Value
      << "safety campaign mission, seed " + std::to_string(m.seed) + ": " + std::to_string(m.vehicles) + " vehicles, " +
             (m.dense ? "dense " : "sparse ") + m.shape;
  emit_world_and_vehicles(out, layout.starts);
  out << YAML::Key << "formation" << YAML::Value;
  emit_formation(out, m, m.shape);
  out << YAML::Key << "goal" << YAML::Value;
  emit_xy(out, layout.goal);
  emit_obstacles(out, layout.obstacles);
  emit_timeline(out, m, layout.changes);
  out << YAML::Key << "run" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "duration_s" << YAML::Value
      << m.duration_s << YAML::EndMap;
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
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

  MissionLayout layout;
  const double pad = draw_starts(rng, m, layout.starts);
  // Goal: 10-16 m beyond the pad's edge in a random direction.
  const double heading = uniform(rng, -kPi, kPi);
  const Vec2 dir(std::cos(heading), std::sin(heading));
  layout.goal = (pad / 2 + uniform(rng, 10, 16)) * dir;
  draw_obstacles(rng, ranges, m, extent, dir, layout);
  m.obstacles = layout.obstacles.size();
  draw_changes(rng, ranges, extent, m, layout);
  m.last_change_s = layout.changes.empty() ? 0.0 : layout.changes.back().at;
  m.duration_s = m.last_change_s + 150.0 + 4.0 * static_cast<double>(m.vehicles);
  m.yaml = mission_yaml(m, layout);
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
  void needed_vehicles(VehicleId self, const SwarmNeighbourhood& swarm, const LocalFormation& formation,
                       std::vector<std::size_t>& indices_out) const override {
    law_->needed_vehicles(self, swarm, formation, indices_out);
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
    if (time + kTimeEpsilon_s < mission.last_change_s) return;  // judge the last mission only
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
