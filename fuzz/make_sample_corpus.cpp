// Writes the seed corpus of fuzz_samples: one file per sample, the selector
// byte of fuzz_samples.cpp followed by the payload a DataReader would receive
// (encapsulation header + CDR), serialized by the generated PubSubTypes.
// Usage: make_sample_corpus DIR. The output is checked in as fuzz/corpus/samples/.
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "swarm_msgs/swarmPubSubTypes.h"

namespace {

namespace msg = swarm::msg;
using eprosima::fastrtps::rtps::SerializedPayload_t;

std::string g_dir;

void write_bytes(const std::string& name, std::uint8_t kind, const std::uint8_t* bytes, std::size_t size) {
  std::ofstream out(g_dir + "/" + name, std::ios::binary);
  out.put(static_cast<char>(kind));
  out.write(reinterpret_cast<const char*>(bytes), static_cast<std::streamsize>(size));
}

template <typename PubSubType>
std::vector<std::uint8_t> serialize(typename PubSubType::type sample) {
  PubSubType type;
  SerializedPayload_t payload(type.getSerializedSizeProvider(&sample)());
  if (!type.serialize(&sample, &payload)) throw std::runtime_error("serialize failed");
  return std::vector<std::uint8_t>(payload.data, payload.data + payload.length);
}

template <typename PubSubType>
void seed(const std::string& name, std::uint8_t kind, typename PubSubType::type sample) {
  const auto bytes = serialize<PubSubType>(sample);
  write_bytes(name, kind, bytes.data(), bytes.size());
}

msg::Vec3 vec(double x, double y, double z) {
  msg::Vec3 v;
  v.x(x); v.y(y); v.z(z);
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_sample_corpus DIR\n");
    return 2;
  }
  g_dir = argv[1];

  msg::Goal goal;
  goal.revision(2); goal.x(3.0); goal.y(2.0); goal.active(true);
  seed<msg::GoalPubSubType>("goal_active", 0, goal);
  goal.revision(3); goal.active(false);
  seed<msg::GoalPubSubType>("goal_cleared", 0, goal);
  // The two payloads that terminate a process without dds/safe_type.hpp:
  // a boolean byte of 2, and an unknown encapsulation kind.
  goal.active(true);
  auto bad_bool = serialize<msg::GoalPubSubType>(goal);
  bad_bool.back() = 2;  // `active` is the last octet of the body
  write_bytes("goal_bool_2", 0, bad_bool.data(), bad_bool.size());
  auto bad_encapsulation = serialize<msg::GoalPubSubType>(goal);
  bad_encapsulation[0] = 0x00; bad_encapsulation[1] = 0xff;
  write_bytes("goal_encapsulation_ff", 0, bad_encapsulation.data(), bad_encapsulation.size());

  msg::ObstacleSet set;
  set.revision(2); set.last_action(msg::OBSTACLE_ADD); set.last_obstacle_id(2);
  std::vector<msg::Obstacle> obstacles(2);
  obstacles[0].obstacle_id(1); obstacles[0].x(0.5); obstacles[0].y(0.5); obstacles[0].radius(0.4);
  obstacles[1].obstacle_id(2); obstacles[1].x(-5); obstacles[1].y(4); obstacles[1].radius(1.0);
  set.obstacles(obstacles);
  seed<msg::ObstacleSetPubSubType>("obstacles_two", 1, set);
  set.obstacles({}); set.revision(3); set.last_action(msg::OBSTACLE_REMOVE);
  seed<msg::ObstacleSetPubSubType>("obstacles_empty", 1, set);

  msg::Formation formation;
  formation.revision(2); formation.name("delta"); formation.member_ids({1, 2, 3}); formation.leader_id(1);
  std::vector<msg::FormationEdge> edges;
  for (auto [i, j] : {std::pair<unsigned, unsigned>{1, 2}, {1, 3}, {2, 3}}) {
    msg::FormationEdge e;
    e.id_i(i); e.id_j(j); e.distance(2.0);
    edges.push_back(e);
  }
  formation.edges(edges); formation.gain_k(1.4); formation.gain_b(3.0); formation.collision_avoidance_distance(1.0);
  seed<msg::FormationPubSubType>("formation_delta", 2, formation);
  edges.pop_back(); edges[1].distance(4.0); formation.name("line"); formation.edges(edges); formation.revision(3);
  seed<msg::FormationPubSubType>("formation_line", 2, formation);

  msg::SwarmState state;
  state.tick(120); state.sim_time(1.2); state.wall_stamp_ns(1700000000000000000LL); state.lockstep(true);
  state.world_epoch(12345); state.formation_revision(1); state.goal_revision(1); state.obstacles_revision(1);
  std::vector<msg::VehicleState> vehicles(3);
  const double positions[3][3] = {{-1.7, -0.2, 1.0}, {-2.8, 1.5, 1.0}, {-2.5, -2.0, 1.0}};
  for (unsigned i = 0; i < 3; ++i) {
    vehicles[i].vehicle_id(i + 1);
    vehicles[i].position(vec(positions[i][0], positions[i][1], positions[i][2]));
    vehicles[i].velocity(vec(0.1, 0.0, 0.0));
    vehicles[i].mode(msg::VEHICLE_ACTIVE);
  }
  state.vehicles(vehicles);
  seed<msg::SwarmStatePubSubType>("state_three", 3, state);

  msg::ControlCommand command;
  command.vehicle_id(2); command.sequence_number(7); command.state_tick(120); command.state_wall_stamp_ns(1);
  command.thrust(9.81); command.tau_theta(0.1); command.tau_phi(-0.1); command.tau_psi(0.0);
  seed<msg::ControlCommandPubSubType>("command", 4, command);

  msg::WorldEvent event;
  event.kind(msg::EVENT_COLLISION_VEHICLES); event.sim_time(3.5); event.vehicle_id(1); event.other_id(2); event.distance(0.2);
  seed<msg::WorldEventPubSubType>("event_collision", 5, event);

  msg::AgentStatus status;
  status.vehicle_id(1); status.state_tick(120); status.sim_time(1.2); status.force(vec(0.5, 0.1, 0));
  msg::FormationEdge error;
  error.id_i(1); error.id_j(2); error.distance(0.05);
  status.formation_errors({error}); status.failsafe_hold(false);
  seed<msg::AgentStatusPubSubType>("status", 6, status);

  msg::WorldInfo info;
  info.scenario("paper_delta"); info.world_epoch(12345); info.vehicle_ids({1, 2, 3});
  info.x_min(-20); info.x_max(20); info.y_min(-20); info.y_max(20); info.z_min(0); info.z_max(20);
  info.physics_rate_hz(1000); info.state_rate_hz(100); info.command_timeout(0.5); info.lockstep(false);
  seed<msg::WorldInfoPubSubType>("world_info", 7, info);
  return 0;
}
