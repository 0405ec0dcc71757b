#pragma once
// Message <-> domain conversions (free functions, no DDS entities), and the
// validation every incoming mission sample passes before it reaches the
// control law.
#include <optional>
#include <string>
#include <vector>

#include "core/agent_views.hpp"
#include "core/formation.hpp"
#include "core/mission.hpp"
#include "core/vehicle_snapshot.hpp"
#include "core/world.hpp"
#include "swarm_msgs/swarm.h"

namespace swarm::dds {

msg::Vec3 to_msg(const Eigen::Vector3d& v);
Eigen::Vector3d from_msg(const msg::Vec3& v);
msg::Vec3 to_msg(const Vec2& v);  // z = 0

msg::VehicleMode to_msg(VehicleMode mode);
VehicleMode from_msg(msg::VehicleMode mode);

msg::VehicleState to_msg(VehicleId id, const QuadState& state, VehicleMode mode);
VehicleSnapshot from_msg(const msg::VehicleState& state);
std::vector<VehicleSnapshot> snapshots_from_msg(const msg::SwarmState& state);

// A view's own state, neighbours and stale count (the header fields are the
// publisher's: tick, times, revisions, pace). `out` is reused, so a tick's
// conversion allocates nothing once the sequences have grown.
void to_msg(const VehicleView& view, msg::VehicleView& out);
// The agent's side: self from own.vehicle_id, tick from the header.
void from_msg(const msg::VehicleView& view, VehicleView& out);

void to_msg(const QuadInput& input, msg::ControlCommand& out);  // fills the four inputs only
QuadInput from_msg(const msg::ControlCommand& command);

msg::Formation to_msg(const Formation& formation, std::uint64_t revision);
Formation from_msg(const msg::Formation& formation);

msg::Goal to_msg(const std::optional<Vec2>& goal, std::uint64_t revision);
std::optional<Vec2> from_msg(const msg::Goal& goal);

msg::ObstacleSet to_msg(const std::vector<Obstacle>& obstacles, std::uint64_t revision,
                        msg::ObstacleAction last_action = msg::OBSTACLE_ADD, std::uint32_t last_id = 0);
std::vector<Obstacle> from_msg(const msg::ObstacleSet& set);

msg::WorldEvent to_msg(const WorldEvent& event);
std::string describe(const msg::WorldEvent& event);
// The world's kind of an event; nullopt for the kinds only the simulator's
// node reports (agent lost / joined).
std::optional<WorldEventKind> from_msg(msg::WorldEventKind kind);
// "collision_vehicles", "failsafe_enter", ...: the kind column of events.csv
// and of the dashboard's event list.
const char* world_event_kind(msg::WorldEventKind kind);

// Validation of incoming mission samples: problems (empty when acceptable).
std::vector<std::string> check_sample(const msg::Goal& goal, const WorldLimits& limits,
                                      const std::vector<Obstacle>& obstacles);
std::vector<std::string> check_sample(const msg::ObstacleSet& set, const WorldLimits& limits);
std::vector<std::string> check_sample(const msg::Formation& formation, const std::vector<VehicleId>& vehicles);

}  // namespace swarm::dds
