// libFuzzer target: the dashboard's request bodies (POST /api/<item>).
//
// Contract under test (ground_station/injection.hpp): request_from_json
// either returns a request of the item's verb, with only fields of that verb,
// or throws std::invalid_argument with a message; injection_event then
// returns the change or throws std::invalid_argument. Anything else --
// another exception type, a crash, a sanitizer report, a hang -- is a
// finding. The first byte picks the item, the rest is the body.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "ground_station/injection.hpp"

namespace {

[[noreturn]] void finding(const char* what, const std::string& detail) {
  std::fprintf(stderr, "fuzz_dashboard_requests: %s: %s\n", what, detail.c_str());
  std::abort();
}

swarm::Mission mission() {
  swarm::Mission m;
  m.formation.name = "delta";
  m.formation.members = {1, 2, 3};
  m.formation.leader = 1;
  m.formation.edges = {{1, 2, 2.0}, {1, 3, 2.0}, {2, 3, 2.0}};
  swarm::Obstacle o;
  o.id = 3;
  o.radius = 0.5;
  m.obstacles = {o};
  return m;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const swarm::Mission current = mission();
  static const char* const items[] = {"goal", "clear-goal", "obstacle", "formation", "leader"};
  if (size == 0) return 0;
  const std::string item = items[data[0] % 5];
  const std::string body(reinterpret_cast<const char*>(data + 1), size - 1);
  try {
    const swarm::InjectionRequest request = swarm::request_from_json(item, body, current);
    if (request.verb != item) finding("a request of another verb", item);
    const swarm::InjectionVerb* verb = swarm::find_injection_verb(item);
    for (const auto& [name, value] : request.fields) {
      bool known = false;
      for (const auto& f : verb->fields) known = known || f.name == name;
      if (!known) finding("a field the verb does not have", name);
    }
    swarm::injection_event(request, current);
  } catch (const std::invalid_argument& e) {
    if (std::string(e.what()).empty()) finding("refused without a message", body);
  }
  return 0;
}
