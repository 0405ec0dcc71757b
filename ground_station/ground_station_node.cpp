#include "ground_station/ground_station_node.hpp"

#include <chrono>
#include <cmath>
#include <ctime>
#include <iostream>
#include <thread>

#include <unistd.h>

#include <spdlog/spdlog.h>

#include "dds/translators.hpp"
#include "swarm_msgs/topics.hpp"

namespace swarm {
namespace {

using Clock = std::chrono::steady_clock;

std::string default_run_dir(const std::string& base, const std::string& scenario) {
  const std::time_t now = std::time(nullptr);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::localtime(&now));
  return base + "/" + scenario + "-" + stamp + "-" + std::to_string(::getpid());
}

const char* event_kind(msg::WorldEventKind k) {
  switch (k) {
    case msg::EVENT_COLLISION_VEHICLES: return "collision_vehicles";
    case msg::EVENT_COLLISION_OBSTACLE: return "collision_obstacle";
    case msg::EVENT_FAILSAFE_ENTER: return "failsafe_enter";
    case msg::EVENT_FAILSAFE_EXIT: return "failsafe_exit";
    case msg::EVENT_AGENT_LOST: return "agent_lost";
    case msg::EVENT_AGENT_JOINED: return "agent_joined";
    case msg::EVENT_OUT_OF_BOUNDS: return "out_of_bounds";
    case msg::EVENT_GROUND_IMPACT: return "ground_impact";
  }
  return "unknown";
}

}  // namespace

GroundStationNode::GroundStationNode(const Scenario& scenario, const dds::ParticipantOptions& dds_options)
    : scenario_(scenario) {
  participant_ = std::make_unique<dds::Participant>(dds_options);
  mission_listener_ = std::make_unique<dds::MissionListener>(*participant_, scenario_.vehicle_ids(), scenario_.world.limits);
  mission_publisher_ = std::make_unique<dds::MissionPublisher>(*participant_);
}

GroundStationNode::~GroundStationNode() {
  state_reader_.reset();
  status_reader_.reset();
  event_reader_.reset();
  mission_listener_.reset();
}

void GroundStationNode::on_state(const msg::SwarmState& s) {
  std::lock_guard<std::mutex> lock(mutex_);
  states_.push_back(s);
}
void GroundStationNode::on_status(const msg::AgentStatus& s) {
  std::lock_guard<std::mutex> lock(mutex_);
  statuses_.push_back(s);
}
void GroundStationNode::on_event(const msg::WorldEvent& e) {
  std::lock_guard<std::mutex> lock(mutex_);
  events_.push_back(e);
}

int GroundStationNode::record(const RecordOptions& opt, const std::atomic<bool>& stop) {
  state_reader_ = std::make_unique<dds::Reader<msg::SwarmState, msg::SwarmStatePubSubType>>(
      *participant_, msg::kTopicSwarmState, msg::kQosRecordReader,
      [this](const msg::SwarmState& s, const dds::fdds::SampleInfo&) { on_state(s); });
  status_reader_ = std::make_unique<dds::Reader<msg::AgentStatus, msg::AgentStatusPubSubType>>(
      *participant_, msg::kTopicAgentStatus, msg::kQosRecordReader,
      [this](const msg::AgentStatus& s, const dds::fdds::SampleInfo&) { on_status(s); });
  event_reader_ = std::make_unique<dds::Reader<msg::WorldEvent, msg::WorldEventPubSubType>>(
      *participant_, msg::kTopicWorldEvent, msg::kQosEventReader,
      [this](const msg::WorldEvent& e, const dds::fdds::SampleInfo&) { on_event(e); });

  // The mission: adopt the running one, or publish the scenario's.
  if (opt.publish_mission != "never") {
    bool seen = false;
    if (opt.publish_mission == "auto") {
      // A running swarm shows up as matched mission writers (the simulator
      // keeps the mission); then its transient-local samples follow.
      const auto until = Clock::now() + std::chrono::seconds(2);
      while (Clock::now() < until && mission_listener_->writers_matched() == 0 && !stop.load())
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      seen = mission_listener_->wait_for({1, 1, 1}, mission_listener_->writers_matched() > 0 ? 5.0 : 0.0);
    }
    if (!seen || opt.publish_mission == "always") {
      Mission m = mission_from_scenario(scenario_);
      const auto r = mission_listener_->revisions();
      m.formation_revision = std::max<std::uint64_t>(1, r.formation + (r.formation > 0));
      m.goal_revision = std::max<std::uint64_t>(1, r.goal + (r.goal > 0));
      m.obstacles_revision = std::max<std::uint64_t>(1, r.obstacles + (r.obstacles > 0));
      mission_publisher_->publish(m);
      spdlog::info("published the scenario's mission (revisions {}/{}/{})", m.formation_revision, m.goal_revision,
                   m.obstacles_revision);
    } else {
      spdlog::info("a mission is running (revisions {}/{}/{}): adopting it", mission_listener_->revisions().formation,
                   mission_listener_->revisions().goal, mission_listener_->revisions().obstacles);
    }
  }

  const std::string dir = opt.run_dir.empty() ? default_run_dir(opt.out_base, scenario_.name) : opt.run_dir;
  Mission mission = mission_listener_->mission();
  RunRecorder recorder(dir, scenario_.vehicle_ids(), mission.formation.edges.empty() ? scenario_.formation : mission.formation);
  spdlog::info("recording to {}", recorder.directory());
  std::cout << "run directory: " << recorder.directory() << std::endl;

  RunSummary summary;
  summary.scenario = scenario_.name;
  summary.start_time = -1;
  SettleTracker settle;
  ConvergenceDetector detector{scenario_.run.settle_tolerance, scenario_.run.settle_hold_s};
  dds::MissionRevisions seen_revisions{0, 0, 0};
  std::optional<std::uint64_t> last_tick;
  std::uint32_t epoch = 0;
  double next_live = 0;
  double last_time = 0;
  auto last_state_wall = Clock::now();
  bool got_state = false;
  int exit_code = 0;
  summary.end_reason = "stopped (signal)";

  std::deque<msg::SwarmState> states;
  std::deque<msg::AgentStatus> statuses;
  std::deque<msg::WorldEvent> events;
  bool done = false;
  while (!done) {
    if (stop.load()) break;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      states.swap(states_);
      statuses.swap(statuses_);
      events.swap(events_);
    }
    const bool idle = states.empty() && statuses.empty() && events.empty();
    // Mission changes, logged with the time of the latest state.
    const dds::MissionRevisions r = mission_listener_->revisions();
    if (r.formation != seen_revisions.formation || r.goal != seen_revisions.goal || r.obstacles != seen_revisions.obstacles) {
      mission = mission_listener_->mission();
      recorder.record_mission(last_time, mission, r.goal != seen_revisions.goal, r.obstacles != seen_revisions.obstacles,
                              r.formation != seen_revisions.formation);
      if (seen_revisions.formation > 0 && !opt.quiet) {
        spdlog::info("t={:.2f} mission now: formation '{}' rev {}, goal {} rev {}, {} obstacles rev {}", last_time,
                     mission.formation.name, r.formation,
                     mission.goal ? fmt::format("({:.2f}, {:.2f})", mission.goal->x(), mission.goal->y()) : "none",
                     r.goal, mission.obstacles.size(), r.obstacles);
      }
      seen_revisions = r;
    }
    for (const auto& e : events) {
      recorder.record_event(e.sim_time(), event_kind(e.kind()), e.vehicle_id(), e.other_id(), e.distance(), dds::describe(e));
      if (e.kind() == msg::EVENT_COLLISION_VEHICLES || e.kind() == msg::EVENT_COLLISION_OBSTACLE ||
          e.kind() == msg::EVENT_GROUND_IMPACT) {
        ++summary.collisions;
        spdlog::error("t={:.2f} {}", e.sim_time(), dds::describe(e));
      } else if (e.kind() == msg::EVENT_FAILSAFE_ENTER) {
        ++summary.failsafe_events;
        spdlog::warn("t={:.2f} {}", e.sim_time(), dds::describe(e));
      } else {
        spdlog::info("t={:.2f} {}", e.sim_time(), dds::describe(e));
      }
    }
    events.clear();
    for (const auto& s : statuses) {
      ++summary.status_samples;
      recorder.record_status(s.sim_time(), s.vehicle_id(), Vec2(s.force().x(), s.force().y()), s.thrust(), s.tau_theta(),
                             s.tau_phi(), s.tau_psi(), s.loop_period(), s.state_age(), s.overruns(), s.neighbours_lost(),
                             s.failsafe_hold());
    }
    statuses.clear();
    for (const auto& s : states) {
      if (s.world_epoch() != epoch) {
        if (epoch != 0) spdlog::warn("simulator restarted (new world epoch): tick counting restarts");
        epoch = s.world_epoch();
        last_tick.reset();
      }
      if (last_tick && s.tick() <= *last_tick) continue;  // retransmission or reordering
      if (last_tick && s.tick() > *last_tick + 1) summary.state_ticks_missed += s.tick() - *last_tick - 1;
      // A lockstep run starts at tick 0 for us (the simulator waits for its readers).
      if (!last_tick && s.lockstep() && s.tick() > 0 && summary.state_samples == 0) summary.state_ticks_missed += s.tick();
      last_tick = s.tick();
      got_state = true;
      last_state_wall = Clock::now();
      if (summary.start_time < 0) summary.start_time = s.sim_time();
      summary.clock = s.lockstep() ? "lockstep" : "realtime";
      ++summary.state_samples;
      const auto vehicles = dds::snapshots_from_msg(s);
      recorder.record_states(s.sim_time(), vehicles);
      std::map<VehicleId, Eigen::Vector3d> positions;
      for (const auto& v : vehicles) positions[v.id] = v.state.position;
      const FormationMetrics m = compute_metrics(positions, mission.formation, mission.goal, mission.obstacles);
      recorder.record_errors(s.sim_time(), m);
      settle.update(s.sim_time(), m.max_error);
      summary.min_separation = std::min(summary.min_separation, m.min_separation);
      summary.min_obstacle_clearance = std::min(summary.min_obstacle_clearance, m.min_obstacle_clearance);
      summary.final_metrics = m;
      summary.final_goal = mission.goal;
      summary.end_time = last_time = s.sim_time();
      summary.final_positions.assign(positions.begin(), positions.end());
      summary.settle_time_01 = settle.settle_time(0);
      summary.settle_time_005 = settle.settle_time(1);
      const bool settled = detector.update(s.sim_time(), m);
      if (settled && !summary.settled) {
        summary.settled = true;
        summary.settled_at = s.sim_time();
      }
      if (!settled) summary.settled = false;
      if (!opt.quiet && s.sim_time() + 1e-9 >= next_live) {
        next_live = s.sim_time() + opt.live_interval_s;
        std::cout << fmt::format("t={:7.2f} s  max pair error {:7.4f} m  rms {:7.4f} m  goal error {:7.4f} m  min sep {:6.3f} m",
                                 s.sim_time(), m.max_error, m.rms_error, m.goal_error, m.min_separation)
                  << std::endl;
      }
      if (opt.until_settled && settled) {
        summary.end_reason = "settled";
        done = true;
        break;
      }
      if (opt.duration_s > 0 && s.sim_time() >= opt.duration_s - 1e-9) {
        summary.end_reason = "duration reached";
        if (opt.until_settled) exit_code = 3;
        done = true;
        break;
      }
    }
    states.clear();
    recorder.flush_if_due(summary);
    if (done) break;
    if (got_state && opt.idle_timeout_s > 0 &&
        std::chrono::duration<double>(Clock::now() - last_state_wall).count() > opt.idle_timeout_s) {
      summary.end_reason = "no states for " + fmt::format("{}", opt.idle_timeout_s) + " s";
      exit_code = opt.until_settled ? 3 : 0;
      break;
    }
    if (idle) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  if (summary.start_time < 0) summary.start_time = 0;
  recorder.flush(summary);
  recorder.write_summary(summary, true);
  if (!opt.quiet) std::cout << summary_table(summary) << std::flush;
  spdlog::info("summary written to {}/summary.json", recorder.directory());
  if (summary.collisions > 0) exit_code = exit_code ? exit_code : 0;
  return exit_code;
}

}  // namespace swarm
