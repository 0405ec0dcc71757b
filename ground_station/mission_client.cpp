#include "ground_station/mission_client.hpp"

#include <chrono>
#include <thread>

#include "swarm_msgs/topics.hpp"

namespace swarm {
namespace {

// connect(): how often to look for the world and the vehicles' positions.
constexpr std::chrono::milliseconds kConnectPoll{10};

}  // namespace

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
    std::this_thread::sleep_for(kConnectPoll);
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

}  // namespace swarm
