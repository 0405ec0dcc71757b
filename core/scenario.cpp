#include "core/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "core/formation_shapes.hpp"

namespace swarm {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Error messages are one line (the header's contract, logs and CLI output rely
// on it); values echoed from the file, e.g. a YAML block scalar, may hold line breaks.
std::string one_line(std::string text) {
  std::replace(text.begin(), text.end(), '\n', ' ');
  std::replace(text.begin(), text.end(), '\r', ' ');
  return text;
}

[[noreturn]] void fail(const std::string& field, const std::string& what) {
  throw ScenarioError(one_line(field + ": " + what));
}

std::string join(const std::string& a, const std::string& b) { return a.empty() ? b : a + "." + b; }

// Reads a scalar of type T from node[key] (field path `path`), or returns fallback when absent.
template <typename T>
T get(const YAML::Node& node, const std::string& key, const std::string& path, T fallback) {
  const YAML::Node child = node[key];
  if (!child || child.IsNull()) return fallback;
  if (!child.IsScalar()) fail(join(path, key), "expected a single value");
  try {
    return child.as<T>();
  } catch (const YAML::Exception&) {
    fail(join(path, key), "cannot read '" + child.Scalar() + "' as " +
                              (std::is_same_v<T, std::string> ? "text" : std::is_same_v<T, bool> ? "true/false" : "a number"));
  }
}

double get_number(const YAML::Node& node, const std::string& key, const std::string& path, double fallback) {
  const double v = get<double>(node, key, path, fallback);
  if (!std::isfinite(v)) fail(join(path, key), "must be a finite number");
  return v;
}
double get_positive(const YAML::Node& node, const std::string& key, const std::string& path, double fallback) {
  const double v = get_number(node, key, path, fallback);
  if (!(v > 0)) fail(join(path, key), "must be > 0 (got " + std::to_string(v) + ")");
  return v;
}
double get_non_negative(const YAML::Node& node, const std::string& key, const std::string& path, double fallback) {
  const double v = get_number(node, key, path, fallback);
  if (v < 0) fail(join(path, key), "must be >= 0 (got " + std::to_string(v) + ")");
  return v;
}

std::vector<double> get_numbers(const YAML::Node& node, const std::string& path, std::size_t min_count,
                                std::size_t max_count) {
  if (!node.IsSequence()) fail(path, "expected a list of numbers like [1.0, 2.0]");
  if (node.size() < min_count || node.size() > max_count)
    fail(path, "expected " + (min_count == max_count ? std::to_string(min_count)
                                                     : std::to_string(min_count) + " to " + std::to_string(max_count)) +
                   " numbers, got " + std::to_string(node.size()));
  std::vector<double> out;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string p = path + "[" + std::to_string(i) + "]";
    if (!node[i].IsScalar()) fail(p, "expected a number");
    double v;
    try { v = node[i].as<double>(); } catch (const YAML::Exception&) { fail(p, "cannot read '" + node[i].Scalar() + "' as a number"); }
    if (!std::isfinite(v)) fail(p, "must be a finite number");
    out.push_back(v);
  }
  return out;
}

// Every key a scenario file may hold, per mapping: check_keys refuses any
// other, and scenario_keys() lists them (docs/scenarios.md documents each, a
// unit test keeps the two equal). "[]" marks a list's entries.
struct KeySection {
  const char* path;
  std::vector<const char*> keys;
};
const std::vector<KeySection>& key_sections() {
  static const std::vector<KeySection> sections = {
      {"", {"name", "description", "world", "vehicle", "vehicles", "formation", "goal", "obstacles", "controller",
            "agent", "run", "disturbances", "timeline"}},
      {"world", {"limits", "physics_rate_hz", "state_rate_hz", "command_timeout_s", "collision_distance_m"}},
      {"world.limits", {"x", "y", "z"}},
      {"vehicle", {"mass_kg", "gravity_mps2", "ground_contact"}},
      {"vehicles[]", {"id", "position", "yaw"}},
      {"formation", {"name", "members", "leader", "distances", "edges", "shape", "spacing", "density", "gains",
                     "collision_avoidance_distance"}},
      {"formation.gains", {"k", "b"}},
      {"formation.edges[]", {"i", "j", "distance"}},
      {"goal", {"x", "y"}},
      {"obstacles[]", {"id", "x", "y", "radius"}},
      {"controller", {"law", "flocking", "altitude_setpoint_m", "nested_saturation", "altitude", "yaw", "obstacle",
                      "safety", "gain_normalisation", "bending"}},
      {"controller.flocking", {"lattice_distance_m", "range_ratio", "sigma_epsilon", "bump_alpha", "bump_beta", "phi_a",
                               "phi_b", "c1_alpha", "c2_alpha", "c1_beta", "c2_beta", "c1_gamma", "c2_gamma",
                               "obstacle_distance_ratio", "displacement_per_acceleration_s2"}},
      {"controller.nested_saturation", {"gains", "bounds", "bounds_order"}},
      {"controller.altitude", {"kp", "kv", "max_thrust_ratio"}},
      {"controller.yaw", {"kp", "kv"}},
      {"controller.obstacle", {"k_rep", "influence_distance_m", "max_force_m"}},
      {"controller.safety", {"enabled", "safe_distance_m", "obstacle_margin_m", "decay_rate_per_s",
                             "decay_quadratic_per_m_s", "lookahead_s", "braking_deceleration_m_s2", "range_m",
                             "sidestep", "max_speed_m_s"}},
      {"controller.bending", {"enabled", "gain", "saturation_m", "trust", "collinear_tolerance"}},
      {"agent", {"rate_hz", "input_timeout_s"}},
      {"run", {"duration_s", "settle_tolerance_m", "settle_hold_s"}},
      {"disturbances", {"wind_mps2", "gust_stddev_mps2", "gust_time_constant_s", "position_noise_m",
                        "velocity_noise_mps", "seed"}},
      {"timeline[]", {"at", "goal", "clear_goal", "obstacle_add", "obstacle_move", "obstacle_remove", "formation",
                      "leader"}},
      {"timeline[].obstacle_remove", {"id"}},
  };
  return sections;
}

// Keys that were removed, with what replaces them (refused with that message).
const std::vector<std::pair<std::string, const char*>>& removed_keys() {
  static const std::vector<std::pair<std::string, const char*>> removed = {
      {"controller.vehicle_barrier", "was removed; separation is kept by controller.safety (docs/safety.md)"},
  };
  return removed;
}

// `node` must be a mapping of `section`'s keys (key_sections()); `path` is the
// field path errors name ("vehicles[3]" for the section "vehicles[]").
void check_keys(const YAML::Node& node, const std::string& path, const std::string& section) {
  if (!node.IsMap()) fail(path.empty() ? "scenario" : path, "expected a mapping (key: value lines)");
  const auto& sections = key_sections();
  const auto it = std::find_if(sections.begin(), sections.end(), [&](const KeySection& s) { return section == s.path; });
  if (it == sections.end()) throw std::logic_error("check_keys: no key section '" + section + "'");
  const std::vector<const char*>& allowed = it->keys;
  std::set<std::string> seen;
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    // yaml-cpp keeps the first of two equal keys and ignores the second without a word.
    if (!seen.insert(key).second) fail(join(path, key), "is given twice (the second would be ignored)");
    for (const auto& [removed, message] : removed_keys())
      if (join(section, key) == removed) fail(join(path, key), message);
    if (std::find_if(allowed.begin(), allowed.end(), [&](const char* a) { return key == a; }) == allowed.end()) {
      std::string list;
      for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      fail(join(path, key), "unknown key (allowed here: " + list + ")");
    }
  }
}

VehicleId get_id(const YAML::Node& node, const std::string& key, const std::string& path) {
  const double v = get_number(node, key, path, -1);
  if (v < 1 || v != std::floor(v) || v > 1e6) fail(join(path, key), "must be a whole number from 1 to 1000000");
  return static_cast<VehicleId>(v);
}

Vec2 get_xy(const YAML::Node& node, const std::string& path) {
  if (node.IsSequence()) {
    const auto v = get_numbers(node, path, 2, 2);
    return {v[0], v[1]};
  }
  check_keys(node, path, "goal");
  if (!node["x"] || !node["y"]) fail(path, "needs both x and y");
  return {get_number(node, "x", path, 0), get_number(node, "y", path, 0)};
}

Obstacle parse_obstacle(const YAML::Node& node, const std::string& path, bool id_only = false) {
  Obstacle o;
  if (id_only) {
    check_keys(node, path, "timeline[].obstacle_remove");
    o.id = get_id(node, "id", path);
    return o;
  }
  check_keys(node, path, "obstacles[]");
  for (const char* k : {"id", "x", "y", "radius"})
    if (!node[k]) fail(join(path, k), "is required");
  o.id = get_id(node, "id", path);
  o.center = {get_number(node, "x", path, 0), get_number(node, "y", path, 0)};
  o.radius = get_positive(node, "radius", path, 0);
  return o;
}

void parse_saturation(const YAML::Node& node, const std::string& path, NestedSaturationParams& p) {
  check_keys(node, path, "controller.nested_saturation");
  if (node["gains"]) {
    const auto g = get_numbers(node["gains"], join(path, "gains"), 4, 4);
    for (int i = 0; i < 4; ++i) {
      if (!(g[i] > 0)) fail(join(path, "gains") + "[" + std::to_string(i) + "]", "k" + std::to_string(i + 1) + " must be > 0");
      p.gains[i] = g[i];
    }
  }
  if (node["bounds"]) {
    const auto b = get_numbers(node["bounds"], join(path, "bounds"), 4, 4);
    for (int i = 0; i < 4; ++i) {
      if (!(b[i] > 0)) fail(join(path, "bounds") + "[" + std::to_string(i) + "]", "b" + std::to_string(i + 1) + " must be > 0");
      p.bounds[i] = b[i];
    }
  }
  const std::string order = get<std::string>(node, "bounds_order", path, "b1_outermost");
  if (order == "b1_innermost") p.bounds_order = BoundsOrder::kB1Innermost;
  else if (order == "b1_outermost") p.bounds_order = BoundsOrder::kB1Outermost;
  else fail(join(path, "bounds_order"), "must be b1_innermost (eq. 49) or b1_outermost, got '" + order + "'");
}

// The formation's members: `members:` when given, else those of `previous`
// (a change) or every vehicle.
std::vector<VehicleId> parse_members(const YAML::Node& node, const std::string& path, const std::vector<VehicleId>& ids,
                                     const Formation* previous) {
  std::vector<VehicleId> members = previous ? previous->members : ids;
  if (!node["members"]) return members;
  if (!node["members"].IsSequence()) fail(join(path, "members"), "expected a list of vehicle ids");
  members.clear();
  for (std::size_t i = 0; i < node["members"].size(); ++i) {
    YAML::Node wrap;
    wrap["id"] = node["members"][i];
    members.push_back(get_id(wrap, "id", join(path, "members") + "[" + std::to_string(i) + "]"));
  }
  return members;
}

// `distances:`, a symmetric matrix over the members with a zero diagonal.
Formation formation_from_distances(const YAML::Node& m, const std::string& mp, const std::vector<VehicleId>& members,
                                   VehicleId leader) {
  if (!m.IsSequence()) fail(mp, "expected a square matrix (list of rows)");
  if (m.size() != members.size())
    fail(mp, "has " + std::to_string(m.size()) + " rows but the formation has " + std::to_string(members.size()) + " members");
  Eigen::MatrixXd d(m.size(), m.size());
  for (std::size_t r = 0; r < m.size(); ++r) {
    const auto row = get_numbers(m[r], mp + "[" + std::to_string(r) + "]", m.size(), m.size());
    for (std::size_t c = 0; c < row.size(); ++c) d(r, c) = row[c];
  }
  for (std::size_t r = 0; r < m.size(); ++r) {
    if (d(r, r) != 0) fail(mp + "[" + std::to_string(r) + "][" + std::to_string(r) + "]", "diagonal must be 0");
    for (std::size_t c = r + 1; c < m.size(); ++c) {
      if (d(r, c) != d(c, r))
        fail(mp, "is not symmetric: [" + std::to_string(r) + "][" + std::to_string(c) + "] != [" + std::to_string(c) + "][" + std::to_string(r) + "]");
      if (!(d(r, c) > 0))
        fail(mp + "[" + std::to_string(r) + "][" + std::to_string(c) + "]", "off-diagonal distances must be > 0");
    }
  }
  Formation f = formation_from_matrix(members, leader, d);
  f.name = "custom";
  return f;
}

// `edges:`, a list of {i, j, distance}; `f` keeps everything else.
void formation_edges(const YAML::Node& e, const std::string& path, Formation& f) {
  if (!e.IsSequence()) fail(join(path, "edges"), "expected a list of {i, j, distance}");
  f.edges.clear();
  for (std::size_t k = 0; k < e.size(); ++k) {
    const std::string ep = join(path, "edges") + "[" + std::to_string(k) + "]";
    check_keys(e[k], ep, "formation.edges[]");
    f.edges.push_back({get_id(e[k], "i", ep), get_id(e[k], "j", ep), get_positive(e[k], "distance", ep, 0)});
  }
  f.name = "custom";
}

// `shape:` with its spacing and density (core/formation_shapes.hpp).
Formation formation_from_shape(const YAML::Node& node, const std::string& path, const std::vector<VehicleId>& members,
                               VehicleId leader) {
  ShapeOptions opts;
  opts.spacing = get_positive(node, "spacing", path, 2.0);
  const std::string density = get<std::string>(node, "density", path, "auto");
  if (density == "auto") opts.density = ShapeOptions::Density::kAuto;
  else if (density == "dense") opts.density = ShapeOptions::Density::kDense;
  else if (density == "sparse") opts.density = ShapeOptions::Density::kSparse;
  else fail(join(path, "density"), "must be auto, dense or sparse");
  const std::string shape = get<std::string>(node, "shape", path, "");
  try {
    return make_shape(shape, members, leader, opts);
  } catch (const std::invalid_argument& e) {
    fail(join(path, "shape"), e.what());
  }
}

// A `formation:` mapping; `previous` (a change) supplies what it leaves out.
Formation parse_formation(const YAML::Node& node, const std::string& path, const std::vector<VehicleId>& ids,
                          const Formation* previous) {
  check_keys(node, path, "formation");
  Formation f;
  if (previous) f = *previous;
  const std::vector<VehicleId> members = parse_members(node, path, ids, previous);
  VehicleId leader = previous ? previous->leader : (members.empty() ? 0 : members.front());
  if (node["leader"]) leader = get_id(node, "leader", path);
  const int kinds = (node["distances"] ? 1 : 0) + (node["edges"] ? 1 : 0) + (node["shape"] ? 1 : 0);
  if (kinds > 1) fail(path, "give only one of distances (matrix), edges (list) or shape");
  if (kinds == 0 && !previous) fail(path, "needs distances (matrix), edges (list) or shape");
  PairGains gains = f.gains;
  if (node["gains"]) {
    check_keys(node["gains"], join(path, "gains"), "formation.gains");
    gains.k = get_positive(node["gains"], "k", join(path, "gains"), gains.k);
    gains.b = get_positive(node["gains"], "b", join(path, "gains"), gains.b);
  }
  const double avoidance = get_non_negative(node, "collision_avoidance_distance", path, f.collision_avoidance_distance);
  if (node["distances"]) {
    f = formation_from_distances(node["distances"], join(path, "distances"), members, leader);
  } else if (node["shape"]) {
    f = formation_from_shape(node, path, members, leader);
  } else {
    if (node["edges"]) formation_edges(node["edges"], path, f);
    f.members = members;
    f.leader = leader;
  }
  f.gains = gains;
  f.collision_avoidance_distance = avoidance;
  if (node["name"]) f.name = get<std::string>(node, "name", path, f.name);
  const auto problems = validate_formation(f, ids);
  if (!problems.empty()) fail(path, problems.front());
  return f;
}

void parse_safety(const YAML::Node& node, const std::string& path, SafetyFilterParams& p) {
  check_keys(node, path, "controller.safety");
  p.enabled = get<bool>(node, "enabled", path, p.enabled);
  p.safe_distance = get_positive(node, "safe_distance_m", path, p.safe_distance);
  p.obstacle_margin = get_non_negative(node, "obstacle_margin_m", path, p.obstacle_margin);
  p.decay_rate = get_positive(node, "decay_rate_per_s", path, p.decay_rate);
  p.decay_quadratic = get_non_negative(node, "decay_quadratic_per_m_s", path, p.decay_quadratic);
  p.lookahead = get_non_negative(node, "lookahead_s", path, p.lookahead);
  p.braking_deceleration = get_non_negative(node, "braking_deceleration_m_s2", path, p.braking_deceleration);
  p.range = get_positive(node, "range_m", path, p.range);
  p.sidestep = get_non_negative(node, "sidestep", path, p.sidestep);
  p.max_speed = get_positive(node, "max_speed_m_s", path, p.max_speed);
  if (!(p.range > p.safe_distance)) fail(join(path, "range_m"), "must be larger than safe_distance_m");
}

// A scenario that collides at t = 0 is refused: two vehicles closer than the
// collision distance, or a vehicle starting inside an obstacle.
void check_initial_separation(const Scenario& s) {
  for (std::size_t a = 0; a < s.vehicles.size(); ++a) {
    for (std::size_t b = a + 1; b < s.vehicles.size(); ++b) {
      const double d = (s.vehicles[a].initial.position - s.vehicles[b].initial.position).norm();
      if (d < s.world.collision_distance) {
        std::ostringstream m;
        m << "vehicles " << s.vehicles[a].id << " and " << s.vehicles[b].id << " start " << d
          << " m apart, closer than world.collision_distance_m (" << s.world.collision_distance << ")";
        fail("vehicles", m.str());
      }
    }
  }
  const std::vector<std::pair<VehicleId, Vec2>> positions = [&] {
    std::vector<std::pair<VehicleId, Vec2>> out;
    for (const auto& v : s.vehicles) out.emplace_back(v.id, v.initial.position.head<2>());
    return out;
  }();
  const auto problems = validate_obstacles_clear_of(s.obstacles, positions);
  if (!problems.empty()) fail("obstacles", problems.front());
}

}  // namespace

std::vector<VehicleId> Scenario::vehicle_ids() const {
  std::vector<VehicleId> ids;
  for (const auto& v : vehicles) ids.push_back(v.id);
  return ids;
}

std::string Scenario::unknown_vehicle(const std::vector<VehicleId>& ids) const {
  const auto known = vehicle_ids();
  for (const VehicleId id : ids) {
    if (std::find(known.begin(), known.end(), id) != known.end()) continue;
    std::string list;
    for (const VehicleId k : known) list += (list.empty() ? "" : ", ") + std::to_string(k);
    return "vehicle " + std::to_string(id) + " is not in scenario '" + name + "' (its vehicles: " + list + ")";
  }
  return "";
}

Mission mission_from_scenario(const Scenario& s) {
  Mission m;
  m.formation = s.formation;
  m.goal = s.goal;
  m.obstacles = s.obstacles;
  return m;
}

namespace {

// ---- parse_scenario's steps, in file order; each fills its part of `s` ----

void parse_world(const YAML::Node& w, Scenario& s) {
  check_keys(w, "world", "world");
  s.world.physics_rate_hz = get_positive(w, "physics_rate_hz", "world", s.world.physics_rate_hz);
  s.world.state_rate_hz = get_positive(w, "state_rate_hz", "world", s.world.state_rate_hz);
  if (s.world.state_rate_hz > s.world.physics_rate_hz) fail("world.state_rate_hz", "must not exceed physics_rate_hz");
  s.world.command_timeout_s = get_positive(w, "command_timeout_s", "world", s.world.command_timeout_s);
  s.world.collision_distance = get_positive(w, "collision_distance_m", "world", s.world.collision_distance);
  if (const YAML::Node l = w["limits"]) {
    check_keys(l, "world.limits", "world.limits");
    auto range = [&](const char* k, double& lo, double& hi) {
      if (!l[k]) return;
      const auto v = get_numbers(l[k], std::string("world.limits.") + k, 2, 2);
      if (!(v[0] < v[1])) fail(std::string("world.limits.") + k, "needs [min, max] with min < max");
      lo = v[0];
      hi = v[1];
    };
    range("x", s.world.limits.x_min, s.world.limits.x_max);
    range("y", s.world.limits.y_min, s.world.limits.y_max);
    range("z", s.world.limits.z_min, s.world.limits.z_max);
  }
}

void parse_vehicle_model(const YAML::Node& v, Scenario& s) {
  check_keys(v, "vehicle", "vehicle");
  s.world.vehicle.mass = get_positive(v, "mass_kg", "vehicle", s.world.vehicle.mass);
  s.world.vehicle.gravity = get_positive(v, "gravity_mps2", "vehicle", s.world.vehicle.gravity);
  s.world.vehicle.ground_contact = get<bool>(v, "ground_contact", "vehicle", true);
}

// `vehicles:`, sorted by id into s.vehicles.
void parse_vehicles(const YAML::Node& vs, Scenario& s) {
  if (!vs) fail("vehicles", "is required: a list of {id, position: [x, y, z]}");
  if (!vs.IsSequence() || vs.size() == 0) fail("vehicles", "expected a non-empty list");
  std::set<VehicleId> seen;
  for (std::size_t i = 0; i < vs.size(); ++i) {
    const std::string p = "vehicles[" + std::to_string(i) + "]";
    check_keys(vs[i], p, "vehicles[]");
    VehicleSpec spec;
    spec.id = get_id(vs[i], "id", p);
    if (!seen.insert(spec.id).second) fail(p + ".id", "vehicle id " + std::to_string(spec.id) + " is used twice");
    if (!vs[i]["position"]) fail(p + ".position", "is required");
    const auto pos = get_numbers(vs[i]["position"], p + ".position", 2, 3);
    spec.initial.position = {pos[0], pos[1], pos.size() > 2 ? pos[2] : 0.0};
    if (!s.world.limits.contains(pos[0], pos[1])) {
      std::ostringstream m;
      m << "(" << pos[0] << ", " << pos[1] << ") is outside the world limits " << describe_planar_limits(s.world.limits)
        << " (world.limits)";
      fail(p + ".position", m.str());
    }
    if (spec.initial.position.z() < 0) fail(p + ".position", "z must be >= 0 (the ground)");
    // Radians: the yaw law (eq. 28) turns psi back to 0 unwrapped, so a start
    // outside [-pi, pi] would spin whole turns (and 90 is 90 rad, not degrees).
    const double yaw = get_number(vs[i], "yaw", p, 0.0);
    if (std::abs(yaw) > kPi) {
      std::ostringstream m;
      m << "is in radians and must be within [-3.14159, 3.14159] (got " << yaw << "; " << yaw << " degrees would be "
        << yaw * kPi / 180.0 << ")";
      fail(p + ".yaw", m.str());
    }
    spec.initial.euler.z() = yaw;
    s.vehicles.push_back(spec);
  }
  std::sort(s.vehicles.begin(), s.vehicles.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
}

// Formation, obstacles and goal (the mission at t = 0).
void parse_mission(const YAML::Node& root, Scenario& s) {
  if (!root["formation"]) fail("formation", "is required");
  s.formation = parse_formation(root["formation"], "formation", s.vehicle_ids(), nullptr);
  // A shape's points go to the vehicles nearest them (core/slot_assignment.hpp).
  std::vector<std::pair<VehicleId, Vec2>> starts;
  for (const auto& v : s.vehicles) starts.emplace_back(v.id, v.initial.position.head<2>());
  s.formation = assign_to_positions(s.formation, starts);

  if (root["obstacles"]) {
    const YAML::Node os = root["obstacles"];
    if (!os.IsSequence()) fail("obstacles", "expected a list of {id, x, y, radius}");
    for (std::size_t i = 0; i < os.size(); ++i) s.obstacles.push_back(parse_obstacle(os[i], "obstacles[" + std::to_string(i) + "]"));
    const auto problems = validate_obstacles(s.obstacles, s.world.limits);
    if (!problems.empty()) fail("obstacles", problems.front());
  }
  if (root["goal"] && !root["goal"].IsNull()) {
    s.goal = get_xy(root["goal"], "goal");
    const auto problems = validate_goal(*s.goal, s.world.limits, s.obstacles);
    if (!problems.empty()) fail("goal", problems.front());
  }
}

// `controller.flocking:` (core/flocking.hpp, docs/laws.md).
void parse_flocking(const YAML::Node& f, const std::string& path, FlockingParams& p) {
  check_keys(f, path, "controller.flocking");
  p.lattice_distance = get_number(f, "lattice_distance_m", path, p.lattice_distance);
  p.range_ratio = get_number(f, "range_ratio", path, p.range_ratio);
  p.sigma_epsilon = get_number(f, "sigma_epsilon", path, p.sigma_epsilon);
  p.bump_alpha = get_number(f, "bump_alpha", path, p.bump_alpha);
  p.bump_beta = get_number(f, "bump_beta", path, p.bump_beta);
  p.phi_a = get_number(f, "phi_a", path, p.phi_a);
  p.phi_b = get_number(f, "phi_b", path, p.phi_b);
  p.c1_alpha = get_number(f, "c1_alpha", path, p.c1_alpha);
  p.c2_alpha = get_number(f, "c2_alpha", path, p.c2_alpha);
  p.c1_beta = get_number(f, "c1_beta", path, p.c1_beta);
  p.c2_beta = get_number(f, "c2_beta", path, p.c2_beta);
  p.c1_gamma = get_number(f, "c1_gamma", path, p.c1_gamma);
  p.c2_gamma = get_number(f, "c2_gamma", path, p.c2_gamma);
  p.obstacle_distance_ratio = get_number(f, "obstacle_distance_ratio", path, p.obstacle_distance_ratio);
  p.displacement_per_acceleration = get_number(f, "displacement_per_acceleration_s2", path, p.displacement_per_acceleration);
  const auto problems = validate_flocking(p);
  if (!problems.empty()) fail(path + "." + problems.front().substr(0, problems.front().find(':')),
                              problems.front().substr(problems.front().find(':') + 2));
}

// `controller.law:` and the law's own block.
void parse_law(const YAML::Node& c, ControllerConfig& cc) {
  const std::string law = get<std::string>(c, "law", "controller", "paper");
  if (law == "paper") cc.law = ControlLawKind::kPaper;
  else if (law == "flocking") cc.law = ControlLawKind::kFlocking;
  else fail("controller.law", "must be paper (the potential field, eq. 26) or flocking (Olfati-Saber 2006), got '" + law + "'");
  if (c["flocking"]) {
    if (cc.law != ControlLawKind::kFlocking)
      fail("controller.flocking", "is given but controller.law is " + law + " (set law: flocking, or remove the block)");
    parse_flocking(c["flocking"], "controller.flocking", cc.flocking);
  }
}

// `controller:` (after world and vehicle: the safety distance is checked
// against the collision distance).
void parse_controller(const YAML::Node& c, Scenario& s) {
  ControllerConfig& cc = s.controller;
  if (c) {
    check_keys(c, "controller", "controller");
    parse_law(c, cc);
    cc.altitude_setpoint = get_positive(c, "altitude_setpoint_m", "controller", cc.altitude_setpoint);
    if (c["nested_saturation"]) parse_saturation(c["nested_saturation"], "controller.nested_saturation", cc.position);
    if (const YAML::Node a = c["altitude"]) {
      check_keys(a, "controller.altitude", "controller.altitude");
      cc.altitude.kp = get_positive(a, "kp", "controller.altitude", cc.altitude.kp);
      cc.altitude.kv = get_positive(a, "kv", "controller.altitude", cc.altitude.kv);
      cc.altitude.max_thrust_ratio = get_positive(a, "max_thrust_ratio", "controller.altitude", cc.altitude.max_thrust_ratio);
      if (cc.altitude.max_thrust_ratio <= 1.0) fail("controller.altitude.max_thrust_ratio", "must be > 1 or the vehicle cannot hover");
    }
    if (const YAML::Node y = c["yaw"]) {
      check_keys(y, "controller.yaw", "controller.yaw");
      cc.yaw.kp = get_positive(y, "kp", "controller.yaw", cc.yaw.kp);
      cc.yaw.kv = get_positive(y, "kv", "controller.yaw", cc.yaw.kv);
    }
    if (const YAML::Node o = c["obstacle"]) {
      check_keys(o, "controller.obstacle", "controller.obstacle");
      cc.obstacle.k_rep = get_positive(o, "k_rep", "controller.obstacle", cc.obstacle.k_rep);
      cc.obstacle.influence_distance = get_positive(o, "influence_distance_m", "controller.obstacle", cc.obstacle.influence_distance);
      cc.obstacle.max_force = get_positive(o, "max_force_m", "controller.obstacle", cc.obstacle.max_force);
    }
    if (c["safety"]) parse_safety(c["safety"], "controller.safety", cc.safety);
    if (const YAML::Node b = c["bending"]) {
      const std::string path = "controller.bending";
      check_keys(b, path, "controller.bending");
      cc.bending.enabled = get<bool>(b, "enabled", path, cc.bending.enabled);
      cc.bending.gain = get_positive(b, "gain", path, cc.bending.gain);
      cc.bending.saturation_m = get_positive(b, "saturation_m", path, cc.bending.saturation_m);
      cc.bending.trust = get_positive(b, "trust", path, cc.bending.trust);
      cc.bending.collinear_tolerance = get_positive(b, "collinear_tolerance", path, cc.bending.collinear_tolerance);
      // Above 1e-2 the corners of a 30-gon would count as straight and be pulled flat.
      if (!(cc.bending.collinear_tolerance <= 1e-2))
        fail(join(path, "collinear_tolerance"), "must be <= 0.01 (a relative slack in L_jm + L_mk = L_jk)");
    }
    const std::string norm = get<std::string>(c, "gain_normalisation", "controller", "degree");
    if (norm == "degree") cc.gain_normalisation = GainNormalisation::kDegree;
    else if (norm == "none") cc.gain_normalisation = GainNormalisation::kNone;
    else fail("controller.gain_normalisation", "must be degree (K_ij = 4 K / (d_i + d_j)) or none (the paper's K), got '" + norm + "'");
  }
  if (cc.safety.enabled && !(cc.safety.safe_distance > s.world.collision_distance))
    fail("controller.safety.safe_distance_m", "must be larger than world.collision_distance_m (" +
                                                  std::to_string(s.world.collision_distance) + ")");
}

void parse_agent_and_run(const YAML::Node& root, Scenario& s) {
  if (const YAML::Node a = root["agent"]) {
    check_keys(a, "agent", "agent");
    s.agent.rate_hz = get_positive(a, "rate_hz", "agent", s.agent.rate_hz);
    s.agent.input_timeout_s = get_positive(a, "input_timeout_s", "agent", s.agent.input_timeout_s);
  }
  if (const YAML::Node r = root["run"]) {
    check_keys(r, "run", "run");
    s.run.duration_s = get_positive(r, "duration_s", "run", s.run.duration_s);
    s.run.settle_tolerance = get_positive(r, "settle_tolerance_m", "run", s.run.settle_tolerance);
    s.run.settle_hold_s = get_non_negative(r, "settle_hold_s", "run", s.run.settle_hold_s);
  }
}

void parse_disturbances(const YAML::Node& d, Scenario& s) {
  check_keys(d, "disturbances", "disturbances");
  auto& dist = s.world.disturbances;
  if (d["wind_mps2"]) {
    const auto w = get_numbers(d["wind_mps2"], "disturbances.wind_mps2", 2, 2);
    dist.wind_acceleration = {w[0], w[1]};
  }
  dist.gust_stddev = get_non_negative(d, "gust_stddev_mps2", "disturbances", 0.0);
  dist.gust_time_constant = get_positive(d, "gust_time_constant_s", "disturbances", dist.gust_time_constant);
  dist.position_noise_stddev = get_non_negative(d, "position_noise_m", "disturbances", 0.0);
  dist.velocity_noise_stddev = get_non_negative(d, "velocity_noise_mps", "disturbances", 0.0);
  // A whole number a double holds exactly: casting 1e30 to uint64 was
  // undefined behaviour and 1.5 silently became 1 (found by fuzz/fuzz_scenario).
  const double seed = get_non_negative(d, "seed", "disturbances", 1.0);
  if (seed != std::floor(seed) || seed > 9007199254740992.0)
    fail("disturbances.seed", "must be a whole number from 0 to 2^53");
  dist.seed = static_cast<std::uint64_t>(seed);
}

// One timeline entry: `at` and exactly one change. A formation change applies
// on top of `current` (the formation in force before it).
TimelineEvent parse_timeline_event(const YAML::Node& t, const std::string& p, const Scenario& s,
                                   const Formation& current) {
  check_keys(t, p, "timeline[]");
  if (!t["at"]) fail(p + ".at", "is required (simulated seconds)");
  TimelineEvent e;
  e.time = get_non_negative(t, "at", p, 0);
  if (t.size() != 2) fail(p, "needs exactly one change besides 'at'");
  using Kind = TimelineEvent::Kind;
  if (t["goal"]) {
    e.kind = Kind::kGoal;
    e.goal = get_xy(t["goal"], p + ".goal");
    const auto problems = validate_goal(e.goal, s.world.limits, {});
    if (!problems.empty()) fail(p + ".goal", problems.front());
  } else if (t["clear_goal"]) {
    // Only `true`: the key's presence alone used to clear the goal, `false` too.
    if (!get<bool>(t, "clear_goal", p, false)) fail(p + ".clear_goal", "write clear_goal: true (the only value it takes)");
    e.kind = Kind::kClearGoal;
  } else if (t["obstacle_add"]) {
    e.kind = Kind::kObstacleAdd;
    e.obstacle = parse_obstacle(t["obstacle_add"], p + ".obstacle_add");
  } else if (t["obstacle_move"]) {
    e.kind = Kind::kObstacleMove;
    e.obstacle = parse_obstacle(t["obstacle_move"], p + ".obstacle_move");
  } else if (t["obstacle_remove"]) {
    e.kind = Kind::kObstacleRemove;
    e.obstacle = parse_obstacle(t["obstacle_remove"], p + ".obstacle_remove", true);
  } else if (t["leader"]) {
    e.kind = Kind::kLeader;
    e.leader = get_id(t, "leader", p);
    const auto ids = s.vehicle_ids();
    if (!std::binary_search(ids.begin(), ids.end(), e.leader))
      fail(p + ".leader", "names unknown vehicle " + std::to_string(e.leader));
  } else if (t["formation"]) {
    e.kind = Kind::kFormation;
    e.formation = parse_formation(t["formation"], p + ".formation", s.vehicle_ids(), &current);
  }
  return e;
}

// `timeline:`, stably sorted by time. Formation changes chain in file order.
void parse_timeline(const YAML::Node& t, Scenario& s) {
  if (!t.IsSequence()) fail("timeline", "expected a list of {at: seconds, <change>: ...}");
  Formation current = s.formation;
  for (std::size_t i = 0; i < t.size(); ++i) {
    TimelineEvent e = parse_timeline_event(t[i], "timeline[" + std::to_string(i) + "]", s, current);
    if (e.formation) current = *e.formation;
    s.timeline.push_back(std::move(e));
  }
  std::stable_sort(s.timeline.begin(), s.timeline.end(), [](const auto& a, const auto& b) { return a.time < b.time; });
}

}  // namespace

namespace {

// The first line (from 1) whose indentation holds a tab, 0 if none. YAML
// forbids tabs there and yaml-cpp's words for it ("illegal map value") do not say so.
std::size_t first_tab_indented_line(const std::string& text) {
  std::istringstream lines(text);
  std::string line;
  for (std::size_t number = 1; std::getline(lines, line); ++number) {
    const std::size_t indent_end = line.find_first_not_of(" \t");
    if (line.substr(0, indent_end).find('\t') != std::string::npos) return number;
  }
  return 0;
}

}  // namespace

std::vector<std::string> scenario_keys() {
  std::vector<std::string> keys;
  for (const KeySection& section : key_sections())
    for (const char* key : section.keys) keys.push_back(join(section.path, key));
  return keys;
}

Scenario parse_scenario(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    if (const std::size_t tab_line = first_tab_indented_line(text))
      throw ScenarioError(source + ": line " + std::to_string(tab_line) +
                          ": tabs are not allowed in YAML indentation (indent with spaces)");
    throw ScenarioError(source + ": not valid YAML at line " + std::to_string(e.mark.line + 1) + ": " + one_line(e.msg));
  }
  try {
    Scenario s;
    s.source = source;
    if (!root || root.IsNull()) fail("scenario", "file is empty");
    check_keys(root, "", "");
    s.name = get<std::string>(root, "name", "", "unnamed");
    s.description = get<std::string>(root, "description", "", "");
    if (root["world"]) parse_world(root["world"], s);
    if (root["vehicle"]) parse_vehicle_model(root["vehicle"], s);
    s.controller.vehicle = s.world.vehicle;
    parse_vehicles(root["vehicles"], s);
    parse_mission(root, s);
    parse_controller(root["controller"], s);
    s.world.failsafe = s.controller;
    check_initial_separation(s);
    parse_agent_and_run(root, s);
    if (root["disturbances"]) parse_disturbances(root["disturbances"], s);
    if (root["timeline"]) parse_timeline(root["timeline"], s);
    return s;
  } catch (const ScenarioError& e) {
    throw ScenarioError(source + ": " + e.what());
  } catch (const YAML::Exception& e) {
    throw ScenarioError(source + ": " + one_line(e.what()));
  }
}

Formation parse_formation_change(const std::string& text, const std::vector<VehicleId>& vehicles,
                                 const Formation& previous) {
  YAML::Node node;
  try {
    node = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ScenarioError("formation: not valid YAML: " + e.msg);
  }
  try {
    return parse_formation(node, "formation", vehicles, &previous);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(std::string("formation: ") + e.what());
  }
}

Formation apply_formation_change(const FormationChange& change, const std::vector<VehicleId>& vehicles,
                                 const Formation& previous) {
  YAML::Node node(YAML::NodeType::Map);
  if (change.shape) node["shape"] = *change.shape;
  if (change.spacing) node["spacing"] = *change.spacing;
  if (change.density) node["density"] = *change.density;
  if (change.distances) {
    YAML::Node rows(YAML::NodeType::Sequence);
    for (const auto& row : *change.distances) {
      YAML::Node cells(YAML::NodeType::Sequence);
      for (const double d : row) cells.push_back(d);
      rows.push_back(cells);
    }
    node["distances"] = rows;
  }
  if (change.members) {
    YAML::Node ids(YAML::NodeType::Sequence);
    for (const VehicleId id : *change.members) ids.push_back(id);
    node["members"] = ids;
  }
  if (change.leader) node["leader"] = *change.leader;
  if (change.name) node["name"] = *change.name;
  try {
    return parse_formation(node, "formation", vehicles, &previous);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(std::string("formation: ") + e.what());
  }
}

Scenario load_scenario(const std::string& path) {
  // An ifstream opens a directory and reads it as empty ("file is empty").
  if (std::filesystem::is_directory(path)) throw ScenarioError(path + ": is a directory, not a scenario file");
  std::ifstream in(path);
  if (!in) throw ScenarioError(path + ": cannot open the scenario file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parse_scenario(buffer.str(), path);
}

}  // namespace swarm
