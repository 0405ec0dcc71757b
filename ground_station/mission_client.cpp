#include "ground_station/mission_client.hpp"

#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <map>
#include <sstream>
#include <thread>

#include <yaml-cpp/yaml.h>

#include "core/scenario.hpp"
#include "swarm_msgs/topics.hpp"

namespace swarm {

MissionClient::MissionClient(const dds::ParticipantOptions& options, bool read_only_if_refused) {
  participant_ = std::make_unique<dds::Participant>(options);
  // Incoming samples were validated by their publisher; the limits here are
  // only a sanity net (the real ones come from swarm/world_info).
  WorldLimits wide{-1e9, 1e9, -1e9, 1e9, -1e9, 1e9};
  listener_ = std::make_unique<dds::MissionListener>(*participant_, std::vector<VehicleId>{}, wide);
  try {
    publisher_ = std::make_unique<dds::MissionPublisher>(*participant_);
  } catch (const dds::DdsError& e) {
    if (!read_only_if_refused) throw;
    read_only_reason_ = std::string("read-only: ") + e.what();
  }
  info_reader_ = std::make_unique<dds::Reader<msg::WorldInfo, msg::WorldInfoPubSubType>>(
      *participant_, msg::kTopicWorldInfo, msg::kQosMissionReader, [this](const msg::WorldInfo& i, const dds::fdds::SampleInfo&) {
        std::lock_guard<std::mutex> lock(mutex_);
        world_.scenario = i.scenario();
        world_.vehicles = i.vehicle_ids();
        world_.limits = {i.x_min(), i.x_max(), i.y_min(), i.y_max(), i.z_min(), i.z_max()};
        world_.lockstep = i.lockstep();
        have_world_ = true;
      });
  state_reader_ = std::make_unique<dds::Reader<msg::SwarmState, msg::SwarmStatePubSubType>>(
      *participant_, msg::kTopicSwarmState, msg::kQosStreamReader, [this](const msg::SwarmState& s, const dds::fdds::SampleInfo&) {
        std::vector<std::pair<VehicleId, Vec2>> positions;
        for (const auto& v : s.vehicles()) positions.emplace_back(v.vehicle_id(), Vec2(v.position().x(), v.position().y()));
        std::lock_guard<std::mutex> lock(mutex_);
        positions_ = std::move(positions);
      });
}

MissionClient::~MissionClient() {
  state_reader_.reset();
  info_reader_.reset();
  listener_.reset();
}

bool MissionClient::connect(double wait_s) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(wait_s));
  if (!listener_->wait_for({1, 1, 1}, wait_s)) return false;
  // The world, and where the vehicles are (so that an obstacle is never put
  // on one); a simulator publishes states at every tick in either clock.
  while (std::chrono::steady_clock::now() < until) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (have_world_ && !positions_.empty()) return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::lock_guard<std::mutex> lock(mutex_);
  return have_world_;
}

Mission MissionClient::mission() const { return listener_->mission(); }

std::optional<WorldView> MissionClient::known_world() const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!have_world_) return std::nullopt;
  return world_;
}

std::vector<std::string> MissionClient::inject(const TimelineEvent& event, double ack_timeout_s) {
  if (!publisher_) return {read_only_reason_};
  Mission m = listener_->mission();
  WorldView world;
  std::vector<std::pair<VehicleId, Vec2>> positions;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    world = world_;
    positions = positions_;
  }
  auto problems = apply_event(m, event, world.limits, world.vehicles, positions);
  if (!problems.empty()) return problems;
  using Kind = TimelineEvent::Kind;
  switch (event.kind) {
    case Kind::kGoal:
    case Kind::kClearGoal: publisher_->publish_goal(m.goal, m.revisions.goal); break;
    case Kind::kObstacleAdd: publisher_->publish_obstacles(m.obstacles, m.revisions.obstacles, msg::OBSTACLE_ADD, event.obstacle.id); break;
    case Kind::kObstacleMove: publisher_->publish_obstacles(m.obstacles, m.revisions.obstacles, msg::OBSTACLE_MOVE, event.obstacle.id); break;
    case Kind::kObstacleRemove: publisher_->publish_obstacles(m.obstacles, m.revisions.obstacles, msg::OBSTACLE_REMOVE, event.obstacle.id); break;
    case Kind::kFormation:
    case Kind::kLeader: publisher_->publish_formation(m.formation, m.revisions.formation); break;
  }
  // The simulator mirrors the newest revision (it is the mission's keeper), so
  // once every reader acknowledged, this process may exit without the change
  // dying with it.
  if (!publisher_->wait_for_acknowledgments(ack_timeout_s))
    return {"the change was published but not acknowledged by every reader within " + std::to_string(ack_timeout_s) + " s"};
  return {};
}

namespace {

std::map<std::string, std::string> flags_of(const std::vector<std::string>& words, std::size_t first,
                                            std::initializer_list<const char*> allowed) {
  std::map<std::string, std::string> out;
  for (std::size_t i = first; i < words.size(); ++i) {
    const std::string& w = words[i];
    if (w.rfind("--", 0) != 0) throw std::invalid_argument("unexpected '" + w + "' (flags look like --x 5)");
    const std::string key = w.substr(2);
    bool ok = false;
    for (const char* a : allowed) ok = ok || key == a;
    if (!ok) {
      std::string list;
      for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + "--" + a;
      throw std::invalid_argument("unknown flag " + w + " (allowed: " + list + ")");
    }
    if (i + 1 >= words.size()) throw std::invalid_argument(w + " needs a value");
    out[key] = words[++i];
  }
  return out;
}

// A decimal number, strictly: "5", "-1.5", "2e-3" (and nan / inf, which the
// mission validation rejects with its own message). Not "0x10" (strtod's hex),
// not "5m"; a value too small to represent is taken as the nearest double
// (1e-400 -> 0), one too large is an error.
double number(const std::map<std::string, std::string>& f, const std::string& key) {
  const auto it = f.find(key);
  if (it == f.end()) throw std::invalid_argument("--" + key + " is required");
  const std::string& text = it->second;
  const char* first = text.data();
  const char* last = first + text.size();
  if (first != last && *first == '+') ++first;  // from_chars takes no '+'
  double v = 0;
  const auto [end, error] = std::from_chars(first, last, v, std::chars_format::general);
  if (first == last || end != last || (error != std::errc() && error != std::errc::result_out_of_range))
    throw std::invalid_argument("--" + key + " '" + text + "' is not a number");
  if (error == std::errc::result_out_of_range) {
    v = std::strtod(text.c_str(), nullptr);  // underflow: the nearest double; overflow: +-HUGE_VAL
    if (std::isinf(v)) throw std::invalid_argument("--" + key + " '" + text + "' is out of range");
  }
  return v;
}

unsigned whole(const std::map<std::string, std::string>& f, const std::string& key) {
  const double v = number(f, key);
  if (!(v >= 1 && v == std::floor(v) && v < 1e9)) throw std::invalid_argument("--" + key + " must be a whole number >= 1");
  return static_cast<unsigned>(v);
}

// "1,2,3" -> ids (each a whole number >= 1).
YAML::Node member_list(const std::string& text) {
  YAML::Node members(YAML::NodeType::Sequence);
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) members.push_back(whole({{"members", item}}, "members"));
  if (members.size() == 0) throw std::invalid_argument("--members '" + text + "' lists no vehicle id");
  return members;
}

// "[[0,2,2],[2,0,2],[2,2,0]]" -> a sequence of rows of numbers (the shape and
// values are validated by parse_formation_change, with its messages).
YAML::Node distance_matrix(const std::string& text) {
  const std::string bad = "--distances '" + text + "' is not a matrix of numbers like '[[0,2,2],[2,0,2],[2,2,0]]'";
  YAML::Node parsed;
  try {
    parsed = YAML::Load(text);
  } catch (const YAML::Exception&) {
    throw std::invalid_argument(bad);
  }
  if (!parsed.IsSequence()) throw std::invalid_argument(bad);
  YAML::Node rows(YAML::NodeType::Sequence);
  for (const auto& parsed_row : parsed) {
    if (!parsed_row.IsSequence()) throw std::invalid_argument(bad);
    YAML::Node row(YAML::NodeType::Sequence);
    for (const auto& cell : parsed_row) {
      if (!cell.IsScalar()) throw std::invalid_argument(bad);
      row.push_back(number({{"distances", cell.Scalar()}}, "distances"));
    }
    rows.push_back(row);
  }
  return rows;
}

// The formation flags as the YAML mapping parse_formation_change reads, built
// from typed values with yaml-cpp's emitter: user text is a quoted scalar or
// a checked sequence, never pasted into YAML ("--name 'x, leader: 3'" is a name).
std::string formation_mapping(const std::map<std::string, std::string>& f) {
  YAML::Node node(YAML::NodeType::Map);
  for (const auto& [key, value] : f) {
    if (key == "spacing") {
      node[key] = number(f, key);
    } else if (key == "leader") {
      node[key] = whole(f, key);
    } else if (key == "members") {
      node[key] = member_list(value);
    } else if (key == "distances") {
      node[key] = distance_matrix(value);
    } else {
      node[key] = value;  // shape, density, name: strings, validated by parse_formation_change
    }
  }
  YAML::Emitter out;
  out << YAML::Flow << node;
  return out.c_str();
}

}  // namespace

TimelineEvent parse_injection(const std::vector<std::string>& words, const Mission& current) {
  if (words.empty()) throw std::invalid_argument("empty command; " + injection_help());
  TimelineEvent e;
  const std::string& cmd = words[0];
  if (cmd == "goal") {
    const auto f = flags_of(words, 1, {"x", "y"});
    e.kind = TimelineEvent::Kind::kGoal;
    e.goal = {number(f, "x"), number(f, "y")};
  } else if (cmd == "clear-goal") {
    flags_of(words, 1, {});
    e.kind = TimelineEvent::Kind::kClearGoal;
  } else if (cmd == "obstacle") {
    if (words.size() < 2) throw std::invalid_argument("obstacle needs add, move or remove");
    const std::string& action = words[1];
    if (action == "remove") {
      const auto f = flags_of(words, 2, {"id"});
      e.kind = TimelineEvent::Kind::kObstacleRemove;
      e.obstacle.id = whole(f, "id");
    } else if (action == "add" || action == "move") {
      const auto f = flags_of(words, 2, {"id", "x", "y", "radius"});
      e.kind = action == "add" ? TimelineEvent::Kind::kObstacleAdd : TimelineEvent::Kind::kObstacleMove;
      e.obstacle.id = whole(f, "id");
      e.obstacle.center = {number(f, "x"), number(f, "y")};
      e.obstacle.radius = number(f, "radius");
      if (!std::isfinite(e.obstacle.radius) || e.obstacle.radius <= 0)
        throw std::invalid_argument("--radius must be a finite number > 0");
    } else {
      throw std::invalid_argument("obstacle needs add, move or remove, not '" + action + "'");
    }
  } else if (cmd == "leader") {
    const auto f = flags_of(words, 1, {"id"});
    e.kind = TimelineEvent::Kind::kLeader;
    e.leader = whole(f, "id");
  } else if (cmd == "formation") {
    std::string yaml;
    const auto f = flags_of(words, 1, {"shape", "spacing", "density", "distances", "members", "leader", "name"});
    yaml = formation_mapping(f);
    e.kind = TimelineEvent::Kind::kFormation;
    try {
      e.formation = parse_formation_change(yaml, current.formation.members, current.formation);
    } catch (const ScenarioError& err) {
      throw std::invalid_argument(err.what());
    }
  } else {
    throw std::invalid_argument("unknown command '" + cmd + "'; " + injection_help());
  }
  return e;
}

std::string injection_help() {
  return "commands:\n"
         "  goal --x X --y Y                          move the goal (m)\n"
         "  clear-goal                                no goal: the formation just holds\n"
         "  obstacle add --id N --x X --y Y --radius R\n"
         "  obstacle move --id N --x X --y Y --radius R\n"
         "  obstacle remove --id N\n"
         "  formation --shape NAME [--spacing S] [--density auto|dense|sparse]\n"
         "  formation --distances '[[0,2,2],[2,0,2],[2,2,0]]' [--members 1,2,3] [--leader N]\n"
         "  leader --id N                             change the leader\n";
}

}  // namespace swarm
