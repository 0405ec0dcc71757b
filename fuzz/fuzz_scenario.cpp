// libFuzzer target: the scenario parser on arbitrary bytes.
//
// Contract under test (core/scenario.hpp): parse_scenario either returns a
// Scenario or throws ScenarioError with a one-line message. Anything else --
// another exception type, a crash, a sanitizer report, a hang -- is a finding.
// A scenario that loads must also be usable by the processes that read it:
// its formation validates against its vehicles, its vehicles are sorted and
// unique, its goal and obstacles pass the same checks a mission change passes.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/mission.hpp"
#include "core/scenario.hpp"

namespace {

[[noreturn]] void finding(const char* what, const std::string& detail) {
  std::fprintf(stderr, "fuzz_scenario: %s: %s\n", what, detail.c_str());
  std::abort();
}

void check_loaded(const swarm::Scenario& s) {
  if (s.vehicles.empty()) finding("loaded without vehicles", s.name);
  for (std::size_t i = 1; i < s.vehicles.size(); ++i)
    if (!(s.vehicles[i - 1].id < s.vehicles[i].id)) finding("vehicles not sorted and unique", s.name);
  const auto ids = s.vehicle_ids();
  const auto formation_problems = swarm::validate_formation(s.formation, ids);
  if (!formation_problems.empty()) finding("loaded an invalid formation", formation_problems.front());
  const auto obstacle_problems = swarm::validate_obstacles(s.obstacles, s.world.limits);
  if (!obstacle_problems.empty()) finding("loaded invalid obstacles", obstacle_problems.front());
  if (s.goal) {
    const auto goal_problems = swarm::validate_goal(*s.goal, s.world.limits, s.obstacles);
    if (!goal_problems.empty()) finding("loaded an invalid goal", goal_problems.front());
  }
  if (!(s.world.physics_rate_hz > 0) || !(s.world.state_rate_hz > 0) || s.world.physics_steps_per_tick() < 1)
    finding("loaded non-positive rates", s.name);
  // The mission the simulator starts from, and its timeline, as sim_world applies it.
  swarm::Mission mission = swarm::mission_from_scenario(s);
  for (const auto& event : s.timeline) (void)swarm::apply_event(mission, event, s.world.limits, ids);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    check_loaded(swarm::parse_scenario(text, "<fuzz>"));
  } catch (const swarm::ScenarioError& e) {
    const std::string message = e.what();
    if (message.find('\n') != std::string::npos || message.find('\r') != std::string::npos)
      finding("multi-line error message", message);
    if (message.empty()) finding("empty error message", "");
  }
  // Any other exception propagates: libFuzzer reports it as a crash.
  return 0;
}
