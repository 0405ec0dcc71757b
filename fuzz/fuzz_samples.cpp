// libFuzzer target: what a hostile or broken peer can send.
//
// Input: one selector byte, then the bytes of a serialized payload exactly as
// a DataReader receives them (4-byte CDR encapsulation header + CDR body).
// The payload goes through the same path as in the processes:
//   SafePubSubType<P>::deserialize (dds/safe_type.hpp; what Participant
//   registers), then for mission samples dds::check_sample, and for an
//   accepted sample the code that consumes it (translators, local_formation,
//   agent_cycle, the world).
// Findings: any exception escaping deserialize (Fast DDS 2.9 does not catch
// it: std::terminate), a sanitizer report, a refused payload that is not
// reset to the default sample, an accepted mission sample that breaks an
// invariant the consumers rely on (finite commands from finite states).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "core/agent_cycle.hpp"
#include "core/scenario.hpp"
#include "core/world.hpp"
#include "dds/safe_type.hpp"
#include "dds/translators.hpp"
#include "swarm_msgs/swarmPubSubTypes.h"

namespace {

namespace msg = swarm::msg;
using eprosima::fastrtps::rtps::SerializedPayload_t;

// The world the samples arrive in: the paper's delta (deploy/scenarios/paper_delta.yaml).
const char* const kScenario = R"(
name: fuzz_context
world: {limits: {x: [-20, 20], y: [-20, 20], z: [0, 20]}}
vehicles:
  - {id: 1, position: [-1.7, -0.2, 1.0]}
  - {id: 2, position: [-2.8, 1.5, 1.0]}
  - {id: 3, position: [-2.5, -2.0, 1.0]}
formation:
  leader: 1
  distances: [[0, 2, 2], [2, 0, 2], [2, 2, 0]]
  gains: {k: 1.4, b: 3.0}
goal: {x: 3.0, y: 2.0}
)";

struct Context {
  swarm::Scenario scenario;
  std::vector<swarm::VehicleSnapshot> vehicles;  // finite states, all active
};

const Context& context() {
  static const Context c = [] {
    Context out;
    out.scenario = swarm::parse_scenario(kScenario, "<fuzz context>");
    for (const auto& v : out.scenario.vehicles) out.vehicles.push_back({v.id, v.initial, swarm::VehicleMode::kActive});
    return out;
  }();
  return c;
}

[[noreturn]] void finding(const char* what) {
  std::fprintf(stderr, "fuzz_samples: %s\n", what);
  std::abort();
}

bool finite(const swarm::QuadInput& in) {
  return std::isfinite(in.thrust) && std::isfinite(in.tau_theta) && std::isfinite(in.tau_phi) && std::isfinite(in.tau_psi);
}

// Deserializes like a DataReader would. Returns false for a refused payload
// (after checking that the sample was reset, so no half-read sample escapes).
template <typename PubSubType>
bool take(const std::uint8_t* data, std::size_t size, typename PubSubType::type& sample) {
  swarm::dds::SafePubSubType<PubSubType> type;
  if (size > type.m_typeSize) return false;  // larger than the type's bound: Fast DDS does not deliver it
  SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  if (size > 0) std::memcpy(payload.data, data, size);
  payload.length = static_cast<std::uint32_t>(size);
  // An exception escaping here is the finding (SafePubSubType must catch it).
  if (type.deserialize(&payload, &sample)) return true;
  if (!(sample == typename PubSubType::type{})) finding("refused payload left a partly read sample");
  return false;
}

// The control law with a mission item replaced, as the agents run it.
void fly(const swarm::Formation& formation, const std::optional<swarm::Vec2>& goal,
         const std::vector<swarm::Obstacle>& obstacles) {
  const Context& c = context();
  for (const auto& v : c.vehicles) {
    const swarm::LocalFormation local = swarm::local_formation(formation, v.id);
    const auto r = swarm::agent_cycle(v.id, c.vehicles, local, goal, obstacles, c.scenario.controller);
    if (!r.self_found) finding("agent_cycle lost its own vehicle");
    if (!finite(r.command)) finding("accepted mission sample gives a non-finite command from finite states");
  }
}

void goal_sample(const std::uint8_t* data, std::size_t size) {
  msg::Goal g;
  if (!take<msg::GoalPubSubType>(data, size, g)) return;
  const Context& c = context();
  if (!swarm::dds::check_sample(g, c.scenario.world.limits, c.scenario.obstacles).empty()) return;
  const auto goal = swarm::dds::from_msg(g);
  if (goal && !swarm::validate_goal(*goal, c.scenario.world.limits, c.scenario.obstacles).empty())
    finding("check_sample accepted a goal validate_goal refuses");
  fly(c.scenario.formation, goal, c.scenario.obstacles);
}

void obstacles_sample(const std::uint8_t* data, std::size_t size) {
  msg::ObstacleSet o;
  if (!take<msg::ObstacleSetPubSubType>(data, size, o)) return;
  const Context& c = context();
  if (!swarm::dds::check_sample(o, c.scenario.world.limits).empty()) return;
  const auto obstacles = swarm::dds::from_msg(o);
  for (const auto& ob : obstacles)
    if (!ob.center.allFinite() || !(ob.radius > 0) || !std::isfinite(ob.radius)) finding("accepted a degenerate obstacle");
  fly(c.scenario.formation, c.scenario.goal, obstacles);
}

void formation_sample(const std::uint8_t* data, std::size_t size) {
  msg::Formation f;
  if (!take<msg::FormationPubSubType>(data, size, f)) return;
  const Context& c = context();
  if (!swarm::dds::check_sample(f, c.scenario.vehicle_ids()).empty()) return;
  fly(swarm::dds::from_msg(f), c.scenario.goal, c.scenario.obstacles);
}

void state_sample(const std::uint8_t* data, std::size_t size) {
  msg::SwarmState s;
  if (!take<msg::SwarmStatePubSubType>(data, size, s)) return;
  // No validator for states (the simulator is trusted): only no crash.
  const Context& c = context();
  const auto vehicles = swarm::dds::snapshots_from_msg(s);
  for (const auto& v : c.vehicles) {
    const auto local = swarm::local_formation(c.scenario.formation, v.id);
    (void)swarm::agent_cycle(v.id, vehicles, local, c.scenario.goal, c.scenario.obstacles, c.scenario.controller);
  }
}

void command_sample(const std::uint8_t* data, std::size_t size) {
  msg::ControlCommand m;
  if (!take<msg::ControlCommandPubSubType>(data, size, m)) return;
  const Context& c = context();
  std::vector<std::pair<swarm::VehicleId, swarm::QuadState>> initial;
  for (const auto& v : c.scenario.vehicles) initial.emplace_back(v.id, v.initial);
  swarm::WorldState world = swarm::make_world(initial, c.scenario.world);
  swarm::apply_command(world, m.vehicle_id(), swarm::dds::from_msg(m));
  (void)swarm::advance_tick(world, c.scenario.world);
}

void event_sample(const std::uint8_t* data, std::size_t size) {
  msg::WorldEvent e;
  if (!take<msg::WorldEventPubSubType>(data, size, e)) return;
  (void)swarm::dds::describe(e);  // unknown kinds included
}

void status_sample(const std::uint8_t* data, std::size_t size) {
  msg::AgentStatus s;
  (void)take<msg::AgentStatusPubSubType>(data, size, s);
}

void info_sample(const std::uint8_t* data, std::size_t size) {
  msg::WorldInfo w;
  (void)take<msg::WorldInfoPubSubType>(data, size, w);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::uint8_t kind = data[0];
  ++data;
  --size;
  switch (kind % 8) {
    case 0: goal_sample(data, size); break;
    case 1: obstacles_sample(data, size); break;
    case 2: formation_sample(data, size); break;
    case 3: state_sample(data, size); break;
    case 4: command_sample(data, size); break;
    case 5: event_sample(data, size); break;
    case 6: status_sample(data, size); break;
    case 7: info_sample(data, size); break;
  }
  return 0;
}
