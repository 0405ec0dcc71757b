#pragma once
// The mission changes a ground station can inject into a running swarm, as
// one table of verbs and their fields that every way in reads: the command
// line (`ground_station goal --x 5 --y -1`, its --help and its command list),
// the console (the same words, and `help`), and the dashboard's HTTP API
// (POST /api/goal {"x": 5, "y": -1}, docs/dashboard.md). DDS-free.
//
// Each way in turns its input into an InjectionRequest (typed field values,
// checked strictly: words by request_from_words, JSON by request_from_json),
// and injection_event turns the request into the TimelineEvent to validate
// and publish, so both are checked the same way, with the same messages.
#include <map>
#include <string>
#include <variant>
#include <vector>

#include "core/mission.hpp"

namespace swarm {

enum class InjectionFieldType {
  kNumber,       // a decimal number: words "5", "-1.5", "2e-3"; JSON a number
  kWholeNumber,  // an id, a whole number >= 1
  kText,         // a name: words any text; JSON a string
  kIdList,       // vehicle ids: words "1,2,3"; JSON [1, 2, 3]
  kMatrix,       // desired distances, m: words '[[0,2],[2,0]]'; JSON [[0, 2], [2, 0]]
};

struct InjectionField {
  std::string name;                  // the flag without "--", the JSON key
  InjectionFieldType type;
  std::string metavar;               // in the usage line: X, N, NAME
  std::string help;                  // one line, the CLI's --help
  std::vector<std::string> actions;  // the actions it belongs to; empty: every one
  bool required = false;             // for those actions
};

struct InjectionVerb {
  std::string name;                  // the command, the console word, POST /api/<name>
  std::string help;                  // one line, the CLI's --help
  std::vector<std::string> actions;  // a first word the verb needs (obstacle: add, move, remove); empty: none
  std::vector<InjectionField> fields;
  std::string summary;               // after the usage line in injection_help (empty: none)
};

// goal, clear-goal, obstacle, formation, leader.
const std::vector<InjectionVerb>& injection_verbs();
// nullptr when there is no such verb.
const InjectionVerb* find_injection_verb(const std::string& name);
// "goal, clear-goal, obstacle, formation, leader".
std::string injection_verb_names();
// The usage lines of every verb ("commands:\n  goal --x X --y Y ...").
std::string injection_help();

using InjectionValue = std::variant<double, unsigned, std::string, std::vector<VehicleId>, std::vector<std::vector<double>>>;

struct InjectionRequest {
  std::string verb;
  std::string action;                           // empty for a verb without actions
  std::map<std::string, InjectionValue> fields;  // by field name, of the field's type
};

// The words of a command ("obstacle add --id 2 --x 1 --y 0 --radius 0.4"):
// a verb, its action if it has actions, then --field value pairs of its
// fields. Throws std::invalid_argument with a message for a malformed command
// (unknown verb, action or flag, a flag without a value, a value that is not
// of the field's type, a required field missing).
InjectionRequest request_from_words(const std::vector<std::string>& words);

// A POST body of the HTTP API for `verb`: a JSON object of the verb's fields
// (obstacle: also "action"), each of its JSON type. Strict: known fields
// only, numbers as JSON numbers, whole numbers where an id is meant. For
// obstacle add without "id", the next free id of `current`; a formation
// needs "shape" or "distances". Throws std::invalid_argument with a message
// (the API answers 400 with it).
InjectionRequest request_from_json(const std::string& verb, const std::string& body, const Mission& current);

// The change a request asks for; a formation is built on top of `current`'s
// (its members, leader and gains carry over unless given). Throws
// std::invalid_argument with a message (e.g. a formation the scenario
// loader would refuse, with its message).
TimelineEvent injection_event(const InjectionRequest& request, const Mission& current);

// request_from_words then injection_event: the command line and the console.
TimelineEvent parse_injection(const std::vector<std::string>& words, const Mission& current);

}  // namespace swarm
