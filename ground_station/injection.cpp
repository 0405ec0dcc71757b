#include "ground_station/injection.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "core/scenario.hpp"

namespace swarm {
namespace {

using json = nlohmann::json;
using Type = InjectionFieldType;

std::vector<InjectionVerb> make_verbs() {
  const std::vector<std::string> placed{"add", "move"};
  return {
      {"goal", "set the goal (the formation's centroid target)", {},
       {{"x", Type::kNumber, "X", "goal x, m (world frame)", {}, true},
        {"y", Type::kNumber, "Y", "goal y, m", {}, true}},
       "move the goal (m)"},
      {"clear-goal", "remove the goal (the formation holds where it is)", {}, {}, "no goal: the formation just holds"},
      {"obstacle", "add, move or remove an obstacle (a vertical cylinder)", {"add", "move", "remove"},
       {{"id", Type::kWholeNumber, "N", "obstacle id, a whole number >= 1", {}, true},
        {"x", Type::kNumber, "X", "centre x, m (add, move)", placed, true},
        {"y", Type::kNumber, "Y", "centre y, m (add, move)", placed, true},
        {"radius", Type::kNumber, "R", "radius, m > 0 (add, move)", placed, true}},
       ""},
      {"formation", "change the formation: a named shape or a distance matrix", {},
       {{"shape", Type::kText, "NAME", "line, delta, grid, ring, wedge or hexagon", {}, false},
        {"spacing", Type::kNumber, "S", "shape spacing, m", {}, false},
        {"density", Type::kText, "auto|dense|sparse", "auto, dense or sparse (which pairs are constrained)", {}, false},
        {"distances", Type::kMatrix, "'[[0,2,2],[2,0,2],[2,2,0]]'",
         "desired distances, m, as a matrix: '[[0,2,2],[2,0,2],[2,2,0]]'", {}, false},
        {"members", Type::kIdList, "1,2,3", "vehicle ids of the formation, e.g. 1,2,3 (default: the current members)", {}, false},
        {"leader", Type::kWholeNumber, "N", "leader vehicle id (default: the current leader)", {}, false},
        {"name", Type::kText, "TEXT", "a name for the new formation (shown in logs and the run directory)", {}, false}},
       ""},
      {"leader", "change the leader (the vehicle the goal force acts on)", {},
       {{"id", Type::kWholeNumber, "N", "the new leader's vehicle id", {}, true}},
       "change the leader"},
  };
}

bool applies(const InjectionField& field, const std::string& action) {
  if (field.actions.empty()) return true;
  for (const auto& a : field.actions)
    if (a == action) return true;
  return false;
}

std::vector<const InjectionField*> fields_for(const InjectionVerb& verb, const std::string& action) {
  std::vector<const InjectionField*> out;
  for (const auto& f : verb.fields)
    if (applies(f, action)) out.push_back(&f);
  return out;
}

std::string usage_line(const InjectionVerb& verb, const std::string& action) {
  std::string line = verb.name + (action.empty() ? "" : " " + action);
  for (const InjectionField* f : fields_for(verb, action)) {
    const std::string flag = "--" + f->name + " " + f->metavar;
    line += f->required ? " " + flag : " [" + flag + "]";
  }
  return line;
}

// "  usage" with the summary at column 44, wrapped at 80 columns.
std::string help_line(const std::string& usage, const std::string& summary) {
  std::string out = "  ";
  std::size_t column = 2;
  std::istringstream words(usage);
  std::string word, pending;
  // Keep "[--flag VALUE]" and "--flag VALUE" together when wrapping.
  std::vector<std::string> tokens;
  while (words >> word) {
    if (!pending.empty()) {
      tokens.push_back(pending + " " + word);
      pending.clear();
    } else if (word.rfind("--", 0) == 0 || word.rfind("[--", 0) == 0) {
      pending = word;
    } else {
      tokens.push_back(word);
    }
  }
  if (!pending.empty()) tokens.push_back(pending);
  for (std::size_t i = 0; i < tokens.size(); ++i) {
    if (i > 0 && column + 1 + tokens[i].size() > 80) {
      out += "\n      ";
      column = 6;
    } else if (i > 0) {
      out += " ";
      ++column;
    }
    out += tokens[i];
    column += tokens[i].size();
  }
  if (!summary.empty()) out += std::string(column < 44 ? 44 - column : 1, ' ') + summary;
  return out + "\n";
}

std::string flag_list(const std::vector<const InjectionField*>& fields, const std::string& before, const std::string& after) {
  std::string list;
  for (const InjectionField* f : fields) list += (list.empty() ? "" : ", ") + before + f->name + after;
  return list;
}

// ------------------------------------------------------------ words (text)

// A decimal number, strictly: "5", "-1.5", "2e-3" (and nan / inf, which the
// mission validation rejects with its own message). Not "0x10" (strtod's hex),
// not "5m"; a value too small to represent is taken as the nearest double
// (1e-400 -> 0), one too large is an error.
double number_from_text(const std::string& text, const std::string& key) {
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

unsigned whole_from_text(const std::string& text, const std::string& key) {
  const double v = number_from_text(text, key);
  if (!(v >= 1 && v == std::floor(v) && v < 1e9)) throw std::invalid_argument("--" + key + " must be a whole number >= 1");
  return static_cast<unsigned>(v);
}

// "1,2,3" -> ids (each a whole number >= 1).
std::vector<VehicleId> ids_from_text(const std::string& text, const std::string& key) {
  std::vector<VehicleId> ids;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) ids.push_back(whole_from_text(item, key));
  if (ids.empty()) throw std::invalid_argument("--" + key + " '" + text + "' lists no vehicle id");
  return ids;
}

// "[[0,2,2],[2,0,2],[2,2,0]]" -> rows of numbers (the shape and values are
// validated with the formation, with the scenario loader's messages).
std::vector<std::vector<double>> matrix_from_text(const std::string& text, const std::string& key) {
  const std::string bad = "--" + key + " '" + text + "' is not a matrix of numbers like '[[0,2,2],[2,0,2],[2,2,0]]'";
  YAML::Node parsed;
  try {
    parsed = YAML::Load(text);
  } catch (const YAML::Exception&) {
    throw std::invalid_argument(bad);
  }
  if (!parsed.IsSequence()) throw std::invalid_argument(bad);
  std::vector<std::vector<double>> rows;
  for (const auto& parsed_row : parsed) {
    if (!parsed_row.IsSequence()) throw std::invalid_argument(bad);
    std::vector<double> row;
    for (const auto& cell : parsed_row) {
      if (!cell.IsScalar()) throw std::invalid_argument(bad);
      row.push_back(number_from_text(cell.Scalar(), key));
    }
    rows.push_back(row);
  }
  return rows;
}

InjectionValue value_from_text(const InjectionField& field, const std::string& text) {
  switch (field.type) {
    case Type::kNumber: return number_from_text(text, field.name);
    case Type::kWholeNumber: return whole_from_text(text, field.name);
    case Type::kText: return text;
    case Type::kIdList: return ids_from_text(text, field.name);
    case Type::kMatrix: return matrix_from_text(text, field.name);
  }
  throw std::logic_error("unknown field type");
}

// "--key value" pairs from words[first] on, keys among `allowed`.
std::map<std::string, std::string> flags_of(const std::vector<std::string>& words, std::size_t first,
                                            const std::vector<const InjectionField*>& allowed) {
  std::map<std::string, std::string> out;
  for (std::size_t i = first; i < words.size(); ++i) {
    const std::string& w = words[i];
    if (w.rfind("--", 0) != 0) throw std::invalid_argument("unexpected '" + w + "' (flags look like --x 5)");
    const std::string key = w.substr(2);
    bool ok = false;
    for (const InjectionField* a : allowed) ok = ok || key == a->name;
    if (!ok) throw std::invalid_argument("unknown flag " + w + " (allowed: " + flag_list(allowed, "--", "") + ")");
    if (i + 1 >= words.size()) throw std::invalid_argument(w + " needs a value");
    out[key] = words[++i];
  }
  return out;
}

std::string action_problem(const InjectionVerb& verb) {
  std::string list;
  for (std::size_t i = 0; i < verb.actions.size(); ++i)
    list += (i == 0 ? "" : i + 1 == verb.actions.size() ? " or " : ", ") + verb.actions[i];
  return verb.name + " needs " + list;
}

// ------------------------------------------------------------ JSON

double json_number(const json& v, const std::string& key) {
  if (!v.is_number()) throw std::invalid_argument("\"" + key + "\" must be a number, not " + std::string(v.type_name()));
  if (v.is_number_float() && !std::isfinite(v.get<double>())) throw std::invalid_argument("\"" + key + "\" must be finite");
  return v.get<double>();
}

unsigned json_whole(const json& v, const std::string& key) {
  if (!v.is_number_integer() || v.get<std::int64_t>() < 1 || v.get<std::int64_t>() >= 1000000000)
    throw std::invalid_argument("\"" + key + "\" must be a whole number >= 1");
  return static_cast<unsigned>(v.get<std::int64_t>());
}

std::string json_text(const json& v, const std::string& key) {
  if (!v.is_string()) throw std::invalid_argument("\"" + key + "\" must be a string");
  return v.get<std::string>();
}

InjectionValue value_from_json(const InjectionField& field, const json& v) {
  const std::string& key = field.name;
  switch (field.type) {
    case Type::kNumber: return json_number(v, key);
    case Type::kWholeNumber: return json_whole(v, key);
    case Type::kText: return json_text(v, key);
    case Type::kIdList: {
      if (!v.is_array() || v.empty()) throw std::invalid_argument("\"" + key + "\" must be a non-empty array of vehicle ids");
      std::vector<VehicleId> ids;
      for (const auto& id : v) ids.push_back(json_whole(id, key));
      return ids;
    }
    case Type::kMatrix: {
      const std::string bad = "\"" + key + "\" must be an array of rows of numbers";
      if (!v.is_array()) throw std::invalid_argument(bad);
      std::vector<std::vector<double>> rows;
      for (const auto& row : v) {
        if (!row.is_array()) throw std::invalid_argument(bad);
        std::vector<double> cells;
        for (const auto& cell : row) {
          if (!cell.is_number()) throw std::invalid_argument(bad);
          cells.push_back(cell.get<double>());
        }
        rows.push_back(cells);
      }
      return rows;
    }
  }
  throw std::logic_error("unknown field type");
}

void only_fields(const json& body, const std::vector<std::string>& allowed) {
  for (const auto& [key, value] : body.items()) {
    bool ok = false;
    for (const auto& a : allowed) ok = ok || key == a;
    if (!ok) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "\"" : ", \"") + a + "\"";
      throw std::invalid_argument("unknown field \"" + key + "\" (allowed: " + list + ")");
    }
  }
}

std::vector<std::string> json_keys(const InjectionVerb& verb, const std::vector<const InjectionField*>& fields) {
  std::vector<std::string> keys;
  if (!verb.actions.empty()) keys.push_back("action");
  for (const InjectionField* f : fields) keys.push_back(f->name);
  return keys;
}

// ------------------------------------------------------------ events

template <typename T>
const T& field(const InjectionRequest& r, const std::string& name) {
  const auto it = r.fields.find(name);
  if (it == r.fields.end()) throw std::invalid_argument("--" + name + " is required");
  return std::get<T>(it->second);
}

template <typename T>
std::optional<T> optional_field(const InjectionRequest& r, const std::string& name) {
  const auto it = r.fields.find(name);
  if (it == r.fields.end()) return std::nullopt;
  return std::get<T>(it->second);
}

TimelineEvent formation_event(const InjectionRequest& r, const Mission& current) {
  FormationChange change;
  change.shape = optional_field<std::string>(r, "shape");
  change.spacing = optional_field<double>(r, "spacing");
  change.density = optional_field<std::string>(r, "density");
  change.distances = optional_field<std::vector<std::vector<double>>>(r, "distances");
  change.members = optional_field<std::vector<VehicleId>>(r, "members");
  change.leader = optional_field<unsigned>(r, "leader");
  change.name = optional_field<std::string>(r, "name");
  TimelineEvent e;
  e.kind = TimelineEvent::Kind::kFormation;
  try {
    e.formation = apply_formation_change(change, current.formation.members, current.formation);
  } catch (const ScenarioError& err) {
    throw std::invalid_argument(err.what());
  }
  return e;
}

TimelineEvent obstacle_event(const InjectionRequest& r) {
  TimelineEvent e;
  e.obstacle.id = field<unsigned>(r, "id");
  if (r.action == "remove") {
    e.kind = TimelineEvent::Kind::kObstacleRemove;
    return e;
  }
  e.kind = r.action == "add" ? TimelineEvent::Kind::kObstacleAdd : TimelineEvent::Kind::kObstacleMove;
  e.obstacle.center = {field<double>(r, "x"), field<double>(r, "y")};
  e.obstacle.radius = field<double>(r, "radius");
  if (!std::isfinite(e.obstacle.radius) || e.obstacle.radius <= 0)
    throw std::invalid_argument("--radius must be a finite number > 0");
  return e;
}

}  // namespace

const std::vector<InjectionVerb>& injection_verbs() {
  static const std::vector<InjectionVerb> verbs = make_verbs();
  return verbs;
}

const InjectionVerb* find_injection_verb(const std::string& name) {
  for (const auto& v : injection_verbs())
    if (v.name == name) return &v;
  return nullptr;
}

std::string injection_verb_names() {
  std::string names;
  for (const auto& v : injection_verbs()) names += (names.empty() ? "" : ", ") + v.name;
  return names;
}

std::string injection_help() {
  std::string out = "commands:\n";
  for (const auto& verb : injection_verbs()) {
    if (verb.actions.empty()) out += help_line(usage_line(verb, ""), verb.summary);
    for (const auto& action : verb.actions) out += help_line(usage_line(verb, action), verb.summary);
  }
  return out;
}

InjectionRequest request_from_words(const std::vector<std::string>& words) {
  if (words.empty()) throw std::invalid_argument("empty command; " + injection_help());
  const InjectionVerb* verb = find_injection_verb(words[0]);
  if (!verb) throw std::invalid_argument("unknown command '" + words[0] + "'; " + injection_help());
  InjectionRequest r;
  r.verb = verb->name;
  std::size_t first_flag = 1;
  if (!verb->actions.empty()) {
    if (words.size() < 2) throw std::invalid_argument(action_problem(*verb));
    r.action = words[1];
    bool known = false;
    for (const auto& a : verb->actions) known = known || a == r.action;
    if (!known) throw std::invalid_argument(action_problem(*verb) + ", not '" + r.action + "'");
    first_flag = 2;
  }
  const auto fields = fields_for(*verb, r.action);
  const auto given = flags_of(words, first_flag, fields);
  for (const InjectionField* f : fields) {
    const auto it = given.find(f->name);
    if (it != given.end()) r.fields[f->name] = value_from_text(*f, it->second);
    else if (f->required) throw std::invalid_argument("--" + f->name + " is required");
  }
  return r;
}

InjectionRequest request_from_json(const std::string& verb_name, const std::string& body_text, const Mission& current) {
  json body;
  try {
    body = json::parse(body_text.empty() ? std::string("{}") : body_text);
  } catch (const json::exception& e) {  // parse_error, or out_of_range for 1e999
    throw std::invalid_argument(std::string("the body is not JSON (") + e.what() + ")");
  }
  if (!body.is_object()) throw std::invalid_argument("the body must be a JSON object");
  const InjectionVerb* verb = find_injection_verb(verb_name);
  if (!verb) throw std::invalid_argument("unknown item '" + verb_name + "'");
  InjectionRequest r;
  r.verb = verb->name;
  std::vector<const InjectionField*> every_field;
  for (const auto& f : verb->fields) every_field.push_back(&f);
  only_fields(body, json_keys(*verb, every_field));
  if (!verb->actions.empty()) {
    if (!body.contains("action")) throw std::invalid_argument("\"action\" is required");
    r.action = json_text(body.at("action"), "action");
    bool known = false;
    std::string list;
    for (std::size_t i = 0; i < verb->actions.size(); ++i) {
      known = known || verb->actions[i] == r.action;
      list += (i == 0 ? "" : i + 1 == verb->actions.size() ? " or " : ", ") + ("\"" + verb->actions[i] + "\"");
    }
    if (!known) throw std::invalid_argument("\"action\" must be " + list);
  }
  const auto fields = fields_for(*verb, r.action);
  only_fields(body, json_keys(*verb, fields));
  // Obstacle add: the next free id unless one is given.
  if (r.verb == "obstacle" && r.action == "add" && !body.contains("id")) {
    unsigned next = 1;
    for (const auto& o : current.obstacles) next = std::max(next, o.id + 1);
    r.fields["id"] = next;
  }
  for (const InjectionField* f : fields)
    if (f->required && !body.contains(f->name) && !r.fields.count(f->name))
      throw std::invalid_argument("\"" + f->name + "\" is required");
  if (r.verb == "formation" && !body.contains("shape") && !body.contains("distances"))
    throw std::invalid_argument("\"shape\" or \"distances\" is required");
  for (const InjectionField* f : fields)
    if (body.contains(f->name)) r.fields[f->name] = value_from_json(*f, body.at(f->name));
  return r;
}

TimelineEvent injection_event(const InjectionRequest& r, const Mission& current) {
  TimelineEvent e;
  if (r.verb == "goal") {
    e.kind = TimelineEvent::Kind::kGoal;
    e.goal = {field<double>(r, "x"), field<double>(r, "y")};
  } else if (r.verb == "clear-goal") {
    e.kind = TimelineEvent::Kind::kClearGoal;
  } else if (r.verb == "obstacle") {
    e = obstacle_event(r);
  } else if (r.verb == "leader") {
    e.kind = TimelineEvent::Kind::kLeader;
    e.leader = field<unsigned>(r, "id");
  } else if (r.verb == "formation") {
    e = formation_event(r, current);
  } else {
    throw std::invalid_argument("unknown command '" + r.verb + "'; " + injection_help());
  }
  return e;
}

TimelineEvent parse_injection(const std::vector<std::string>& words, const Mission& current) {
  return injection_event(request_from_words(words), current);
}

}  // namespace swarm
