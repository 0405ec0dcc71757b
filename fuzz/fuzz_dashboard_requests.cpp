// libFuzzer target: the dashboard's request bodies (POST /api/<item>).
//
// Contract under test (ground_station/dashboard_model.hpp): injection_words
// either returns the words of a CLI injection command or throws
// std::invalid_argument with a message. Anything else -- another exception
// type, a crash, a sanitizer report, a hang -- is a finding. The first byte
// picks the item, the rest is the body. Accepted words must be a command
// followed by flag/value pairs ("--x" "5"), as parse_injection reads them.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "ground_station/dashboard_model.hpp"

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
    const auto words = swarm::injection_words(item, body, current);
    if (words.empty() || words[0] != item) finding("words do not start with the item", item);
    std::size_t first_flag = item == "obstacle" ? 2 : 1;
    if (words.size() < first_flag || (words.size() - first_flag) % 2 != 0) finding("flags without values", body);
    for (std::size_t i = first_flag; i < words.size(); i += 2)
      if (words[i].rfind("--", 0) != 0) finding("a value where a flag belongs", words[i]);
  } catch (const std::invalid_argument& e) {
    if (std::string(e.what()).empty()) finding("refused without a message", body);
  }
  return 0;
}
