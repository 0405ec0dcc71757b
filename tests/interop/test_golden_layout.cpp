// The golden layout of every wire type (label unit; no DDS participant): a
// sample of each type with fixed, distinct field values, serialized by its
// generated PubSubType exactly as a DataWriter serializes it (XCDR1 with its
// encapsulation header), must give the bytes recorded in golden_layout.txt
// under the type's name, which carries the contract version
// (swarm::msg::v<kContractVersion>::Type). A layout change without the version
// bump (a field added, removed, reordered or retyped, a bound changed) breaks
// this test; a bump renames every type, so the table must be regenerated and
// committed with it. The table also holds each type's maximum serialized size,
// which moves with every bound. Each field gets a value of its own (doubles,
// integers and booleans from one counter; enums their last enumerator), so
// that swapping two fields of one type changes the bytes too. An enumerator
// appended after the last one changes no sample: the rule in idl/swarm.idl
// still asks for the bump.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "swarm_msgs/swarmPubSubTypes.h"

namespace swarm::msg {
namespace {

// Fixed, distinct values, one per call.
class Filler {
 public:
  double d() { return 0.5 + static_cast<double>(++n_) * 1.25; }
  std::uint32_t u32() { return static_cast<std::uint32_t>(++n_); }
  std::uint64_t u64() { return (std::uint64_t{1} << 40) + ++n_; }
  std::int64_t i64() { return -static_cast<std::int64_t>((std::uint64_t{1} << 41) + ++n_); }
  bool b() { return (++n_ % 2) == 1; }

  Vec3 vec3() {
    Vec3 v;
    v.x(d());
    v.y(d());
    v.z(d());
    return v;
  }
  VehicleState vehicle() {
    VehicleState v;
    v.vehicle_id(u32());
    v.position(vec3());
    v.velocity(vec3());
    v.euler(vec3());
    v.euler_rates(vec3());
    v.mode(VEHICLE_FAILSAFE);
    return v;
  }
  SwarmState state() {
    SwarmState s;
    s.tick(u64());
    s.sim_time(d());
    s.wall_stamp_ns(i64());
    s.lockstep(b());
    s.world_epoch(u32());
    s.formation_revision(u64());
    s.goal_revision(u64());
    s.obstacles_revision(u64());
    s.real_time_factor(d());
    s.late_ticks(u64());
    s.slow_windows(u64());
    s.vehicles({vehicle(), vehicle()});
    return s;
  }
  NeighbourState neighbour() {
    NeighbourState n;
    n.state(vehicle());
    n.state_tick(u64());
    return n;
  }
  VehicleView view() {
    VehicleView v;
    v.tick(u64());
    v.sim_time(d());
    v.wall_stamp_ns(i64());
    v.lockstep(b());
    v.world_epoch(u32());
    v.formation_revision(u64());
    v.goal_revision(u64());
    v.obstacles_revision(u64());
    v.real_time_factor(d());
    v.late_ticks(u64());
    v.slow_windows(u64());
    v.own(vehicle());
    v.neighbours({neighbour(), neighbour()});
    v.neighbours_stale(u32());
    return v;
  }
  SwarmStateBatch batch() {
    SwarmStateBatch b;
    b.world_epoch(u32());
    b.states({state(), state()});
    return b;
  }
  RecorderAck ack() {
    RecorderAck a;
    a.world_epoch(u32());
    a.tick(u64());
    return a;
  }
  ControlCommand command() {
    ControlCommand c;
    c.vehicle_id(u32());
    c.sequence_number(u64());
    c.state_tick(u64());
    c.state_wall_stamp_ns(i64());
    c.thrust(d());
    c.tau_theta(d());
    c.tau_phi(d());
    c.tau_psi(d());
    c.not_commanding(b());
    return c;
  }
  CommandBatch command_batch() {
    CommandBatch b;
    b.commands({command(), command()});
    return b;
  }
  Goal goal() {
    Goal g;
    g.revision(u64());
    g.x(d());
    g.y(d());
    g.active(b());
    return g;
  }
  Obstacle obstacle() {
    Obstacle o;
    o.obstacle_id(u32());
    o.x(d());
    o.y(d());
    o.radius(d());
    return o;
  }
  ObstacleSet obstacles() {
    ObstacleSet s;
    s.revision(u64());
    s.last_action(OBSTACLE_REMOVE);
    s.last_obstacle_id(u32());
    s.obstacles({obstacle(), obstacle()});
    return s;
  }
  FormationEdge edge() {
    FormationEdge e;
    e.id_i(u32());
    e.id_j(u32());
    e.distance(d());
    return e;
  }
  Formation formation() {
    Formation f;
    f.revision(u64());
    f.name("golden");
    f.member_ids({u32(), u32(), u32()});
    f.leader_id(u32());
    f.edges({edge(), edge()});
    f.gain_k(d());
    f.gain_b(d());
    f.collision_avoidance_distance(d());
    return f;
  }
  AgentStatus status() {
    AgentStatus s;
    s.vehicle_id(u32());
    s.state_tick(u64());
    s.sim_time(d());
    s.force(vec3());
    s.formation_force(vec3());
    s.goal_force(vec3());
    s.obstacle_force(vec3());
    s.thrust(d());
    s.tau_theta(d());
    s.tau_phi(d());
    s.tau_psi(d());
    s.formation_errors({edge(), edge()});
    s.loop_period(d());
    s.overruns(u64());
    s.state_age(d());
    s.neighbours_lost(u32());
    s.samples_rejected(u64());
    s.failsafe_hold(b());
    return s;
  }
  WorldInfo info() {
    WorldInfo w;
    w.scenario("golden");
    w.world_epoch(u32());
    w.vehicle_ids({u32(), u32(), u32()});
    w.x_min(d());
    w.x_max(d());
    w.y_min(d());
    w.y_max(d());
    w.z_min(d());
    w.z_max(d());
    w.physics_rate_hz(d());
    w.state_rate_hz(d());
    w.command_timeout(d());
    w.lockstep(b());
    return w;
  }
  WorldEvent event() {
    WorldEvent e;
    e.kind(EVENT_GROUND_IMPACT);
    e.sim_time(d());
    e.vehicle_id(u32());
    e.other_id(u32());
    e.distance(d());
    return e;
  }

 private:
  std::uint64_t n_ = 0;
};

struct Layout {
  std::uint32_t size = 0;       // bytes of the sample, encapsulation included
  std::uint32_t max_size = 0;   // the type's maximum (PubSubType::m_typeSize): moves with every bound
  std::uint64_t fnv1a64 = 0;    // of the sample's bytes
};

std::uint64_t fnv1a64(const unsigned char* data, std::size_t n) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (std::size_t i = 0; i < n; ++i) h = (h ^ data[i]) * 0x100000001b3ull;
  return h;
}

// Serializes `sample` into `payload` (a fresh one) of exactly the type's
// maximum size, as a PREALLOCATED writer does; false if it does not fit.
template <typename PubSubType, typename T>
bool serialize(T& sample, eprosima::fastrtps::rtps::SerializedPayload_t& payload) {
  PubSubType type;
  payload.reserve(type.m_typeSize);
  return type.serialize(&sample, &payload);
}
template <typename PubSubType, typename T>
bool fits(T& sample) {
  eprosima::fastrtps::rtps::SerializedPayload_t payload;
  return serialize<PubSubType>(sample, payload);
}

template <typename PubSubType, typename T>
std::pair<std::string, Layout> layout_of(T sample) {
  PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload;
  EXPECT_TRUE(serialize<PubSubType>(sample, payload)) << type.getName();
  return {type.getName(), {payload.length, type.m_typeSize, fnv1a64(payload.data, payload.length)}};
}

std::map<std::string, Layout> measured_layouts() {
  Filler f;
  std::map<std::string, Layout> out;
  auto add = [&](std::pair<std::string, Layout> entry) { out.insert(std::move(entry)); };
  add(layout_of<Vec3PubSubType>(f.vec3()));
  add(layout_of<VehicleStatePubSubType>(f.vehicle()));
  add(layout_of<SwarmStatePubSubType>(f.state()));
  add(layout_of<NeighbourStatePubSubType>(f.neighbour()));
  add(layout_of<VehicleViewPubSubType>(f.view()));
  add(layout_of<SwarmStateBatchPubSubType>(f.batch()));
  add(layout_of<RecorderAckPubSubType>(f.ack()));
  add(layout_of<ControlCommandPubSubType>(f.command()));
  add(layout_of<CommandBatchPubSubType>(f.command_batch()));
  add(layout_of<GoalPubSubType>(f.goal()));
  add(layout_of<ObstaclePubSubType>(f.obstacle()));
  add(layout_of<ObstacleSetPubSubType>(f.obstacles()));
  add(layout_of<FormationEdgePubSubType>(f.edge()));
  add(layout_of<FormationPubSubType>(f.formation()));
  add(layout_of<AgentStatusPubSubType>(f.status()));
  add(layout_of<WorldInfoPubSubType>(f.info()));
  add(layout_of<WorldEventPubSubType>(f.event()));
  return out;
}

std::string table_line(const std::string& name, const Layout& l) {
  char hash[32];
  std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(l.fnv1a64));
  return name + " " + std::to_string(l.size) + " " + std::to_string(l.max_size) + " " + hash;
}

// golden_layout.txt: "# comment" lines, then "type size max_size fnv1a64" per line.
std::map<std::string, std::string> golden_table() {
  std::ifstream in(SWARM_GOLDEN_LAYOUT_TABLE);
  std::map<std::string, std::string> table;
  std::string line;
  while (std::getline(in, line))
    if (!line.empty() && line[0] != '#') table[line.substr(0, line.find(' '))] = line;
  return table;
}

TEST(GoldenLayout, EveryWireTypeSerializesAsRecordedForItsVersion) {
  const std::map<std::string, std::string> table = golden_table();
  EXPECT_FALSE(table.empty()) << "no table at " << SWARM_GOLDEN_LAYOUT_TABLE;
  std::string all;
  for (const auto& [name, layout] : measured_layouts()) {
    const std::string line = table_line(name, layout);
    all += line + "\n";
    const auto it = table.find(name);
    if (it == table.end()) {
      ADD_FAILURE() << name << " is not in " << SWARM_GOLDEN_LAYOUT_TABLE
                    << " (a new type, or a new contract version: add its line after checking the layout)";
      continue;
    }
    EXPECT_EQ(it->second, line) << name << ": its layout changed without a contract version bump "
                                << "(idl/swarm.idl: kContractVersion and module v<N> together)";
  }
  EXPECT_EQ(table.size(), measured_layouts().size()) << "the table lists types the IDL no longer has";
  if (HasFailure()) std::printf("measured layouts (type size max_size fnv1a64):\n%s", all.c_str());
}

// The bounds the code checks against (kVehiclesMax, kFormationEdgesMax) are the
// literal bounds of the sequences in idl/swarm.idl: a sample at the bound
// fits the type's maximum size, one entry more does not. (A uint32 id
// sequence may have up to 4 bytes of alignment slack in that maximum, so
// those are checked at the bound + 2.)
TEST(GoldenLayout, SequenceBoundsAreTheContractsConstants) {
  Filler f;
  SwarmState state = f.state();
  state.vehicles().assign(kVehiclesMax, f.vehicle());
  EXPECT_TRUE(fits<SwarmStatePubSubType>(state));
  state.vehicles().push_back(f.vehicle());
  EXPECT_FALSE(fits<SwarmStatePubSubType>(state));

  VehicleView view = f.view();
  view.neighbours().assign(kVehiclesMax, f.neighbour());
  EXPECT_TRUE(fits<VehicleViewPubSubType>(view));
  view.neighbours().push_back(f.neighbour());
  EXPECT_FALSE(fits<VehicleViewPubSubType>(view));

  CommandBatch batch;
  batch.commands().assign(kVehiclesMax, f.command());
  EXPECT_TRUE(fits<CommandBatchPubSubType>(batch));
  batch.commands().push_back(f.command());
  EXPECT_FALSE(fits<CommandBatchPubSubType>(batch));

  Formation formation = f.formation();
  formation.name(std::string(kFormationNameMax, 'n'));
  formation.member_ids().assign(kVehiclesMax, 7);
  formation.edges().assign(kFormationEdgesMax, f.edge());
  EXPECT_TRUE(fits<FormationPubSubType>(formation));
  formation.edges().push_back(f.edge());
  EXPECT_FALSE(fits<FormationPubSubType>(formation));
  formation.edges().pop_back();
  formation.member_ids().resize(kVehiclesMax + 2, 7);
  EXPECT_FALSE(fits<FormationPubSubType>(formation));

  WorldInfo info = f.info();
  info.scenario(std::string(64, 's'));
  info.vehicle_ids().assign(kVehiclesMax, 7);
  EXPECT_TRUE(fits<WorldInfoPubSubType>(info));
  info.vehicle_ids().resize(kVehiclesMax + 2, 7);
  EXPECT_FALSE(fits<WorldInfoPubSubType>(info));
}

}  // namespace
}  // namespace swarm::msg
