#include "ground_station/ground_station_node.hpp"

#include <chrono>
#include <cmath>
#include <ctime>
#include <deque>
#include <optional>
#include <iostream>
#include <thread>

#include <unistd.h>

#include <spdlog/spdlog.h>

#include "core/constants.hpp"
#include "dds/translators.hpp"
#include "process/exit_code.hpp"
#include "process/progress.hpp"
#include "swarm_msgs/topics.hpp"

namespace swarm {
namespace {

using Clock = std::chrono::steady_clock;
using process::code;

// --publish-mission auto: how long to look for a running swarm's mission
// writers (the simulator keeps the mission), how often, and then how long to
// wait for their samples.
constexpr std::chrono::seconds kMissionWriterWait{2};
constexpr std::chrono::milliseconds kMissionWriterPoll{10};
constexpr double kRunningMissionWait_s = 5.0;
// The recorder's loop sleeps this long when nothing arrived (the samples wait
// in the readers' queues meanwhile).
constexpr std::chrono::milliseconds kIdlePoll{2};
using process::ExitCode;

std::string default_run_dir(const std::string& base, const std::string& scenario) {
  const std::time_t now = std::time(nullptr);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::localtime(&now));
  return base + "/" + scenario + "-" + stamp + "-" + std::to_string(::getpid());
}

}  // namespace

GroundStationNode::GroundStationNode(const Scenario& scenario, const dds::ParticipantOptions& dds_options)
    : scenario_(scenario) {
  participant_ = std::make_unique<dds::Participant>(dds_options);
  mission_listener_ = std::make_unique<dds::MissionListener>(*participant_, scenario_.vehicle_ids(), scenario_.world.limits);
}

GroundStationNode::~GroundStationNode() {
  batch_reader_.reset();
  ack_writer_.reset();
  status_reader_.reset();
  event_reader_.reset();
  mission_listener_.reset();
}

// Lockstep states that wait in memory before the simulator is held back
// (a recorder slower than the swarm then sets the pace instead of its memory).
constexpr std::size_t kMaxUnackedBacklog = 20000;

// A batch of consecutive ticks (idl/swarm.idl, kTopicStateBatch), reliable
// and in order: holding its last tick means holding every earlier one.
void GroundStationNode::on_batch(const msg::SwarmStateBatch& batch) {
  if (batch.states().empty()) return;
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& s : batch.states()) states_.push_back(s);
  const msg::SwarmState& last = batch.states().back();
  if (!last.lockstep()) return;
  // Acknowledge on the DDS thread as the batch arrives (it is in memory now):
  // the simulator waits only for a recorder that lags its window.
  latest_ack_.world_epoch(last.world_epoch());
  latest_ack_.tick(last.tick());
  ack_withheld_ = states_.size() > kMaxUnackedBacklog;
  if (!ack_withheld_) ack_writer_->write(latest_ack_);
}
void GroundStationNode::on_status(const msg::AgentStatus& s) {
  std::lock_guard<std::mutex> lock(mutex_);
  statuses_.push_back(s);
}
void GroundStationNode::on_event(const msg::WorldEvent& e) {
  std::lock_guard<std::mutex> lock(mutex_);
  events_.push_back(e);
}

struct GroundStationNode::Recording {
  Recording(const RecordOptions& o, const std::string& dir, const Scenario& scenario, const Mission& m)
      : options(o),
        recorder(dir, scenario.vehicle_ids(), m.formation.edges.empty() ? scenario.formation : m.formation),
        mission(m),
        progress(o.duration_s) {
    static_cast<RunStatistics&>(summary) = RunStatistics(scenario.run.settle_tolerance, scenario.run.settle_hold_s);
  }
  const RecordOptions& options;
  RunRecorder recorder;
  Mission mission;
  RunSummary summary;                                          // with the run's RunStatistics
  dds::MissionRevisions seen_revisions{0, 0, 0};
  std::optional<std::uint64_t> last_tick;
  double first_sim_time = 0;                                   // of the first state, for the real-time factor
  std::int64_t first_wall_ns = 0;
  std::uint32_t epoch = 0;
  double next_live = 0;
  ProgressMeter progress;                                      // the live line's total, speed and time left
  double next_slow_note = 0;                                   // sim s: next live line about a slow simulator
  double last_time = 0;                                        // sim s of the latest state
  Clock::time_point last_state_wall = Clock::now();            // idle timeout counts from here
  int exit_code = code(ExitCode::kOk);
  bool done = false;
  std::deque<msg::SwarmState> states;                          // this pass's samples
  std::deque<msg::AgentStatus> statuses;
  std::deque<msg::WorldEvent> events;
};

void GroundStationNode::adopt_or_publish_mission(const RecordOptions& opt, const std::atomic<bool>& stop) {
  if (opt.publish_mission == "never") return;
  bool seen = false;
  if (opt.publish_mission == "auto") {
    // A running swarm shows up as matched mission writers (the simulator
    // keeps the mission); then its transient-local samples follow.
    const auto until = Clock::now() + kMissionWriterWait;
    while (Clock::now() < until && mission_listener_->writers_matched() == 0 && !stop.load())
      std::this_thread::sleep_for(kMissionWriterPoll);
    seen = mission_listener_->wait_for({1, 1, 1}, mission_listener_->writers_matched() > 0 ? kRunningMissionWait_s : 0.0);
  }
  if (!seen || opt.publish_mission == "always") {
    Mission m = mission_from_scenario(scenario_);
    m.revisions = superseding(mission_listener_->revisions());
    // Made only when needed: an observer (record --publish-mission never)
    // has no mission writer, and its DDS Security permissions grant none.
    if (!mission_publisher_) mission_publisher_ = std::make_unique<dds::MissionPublisher>(*participant_);
    mission_publisher_->publish(m);
    spdlog::info("published the scenario's mission (revisions {}/{}/{})", m.revisions.formation, m.revisions.goal,
                 m.revisions.obstacles);
  } else {
    const auto r = mission_listener_->revisions();
    spdlog::info("a mission is running (revisions {}/{}/{}): adopting it", r.formation, r.goal, r.obstacles);
  }
}

bool GroundStationNode::drain(Recording& run) {
  std::lock_guard<std::mutex> lock(mutex_);
  run.states.swap(states_);
  run.statuses.swap(statuses_);
  run.events.swap(events_);
  if (ack_withheld_) {
    ack_writer_->write(latest_ack_);
    ack_withheld_ = false;
  }
  return !(run.states.empty() && run.statuses.empty() && run.events.empty());
}

// Mission changes, logged with the time of the latest state.
void GroundStationNode::handle_mission(Recording& run) {
  const dds::MissionRevisions r = mission_listener_->revisions();
  // The listener's revisions only grow: a changed item is a newer one.
  const MissionItems changed = newer_items(run.seen_revisions, r);
  if (!changed.any()) return;
  run.mission = mission_listener_->mission();
  const Mission& m = run.mission;
  run.recorder.record_mission(run.last_time, m, changed.goal, changed.obstacles, changed.formation);
  if (run.seen_revisions.formation > 0 && !run.options.quiet) {
    spdlog::info("t={:.2f} mission now: formation '{}' rev {}, goal {} rev {}, {} obstacles rev {}", run.last_time,
                 m.formation.name, r.formation, m.goal ? fmt::format("({:.2f}, {:.2f})", m.goal->x(), m.goal->y()) : "none",
                 r.goal, m.obstacles.size(), r.obstacles);
  }
  run.seen_revisions = r;
}

void GroundStationNode::handle_events(Recording& run) {
  for (const auto& e : run.events) {
    run.recorder.record_event(e.sim_time(), dds::world_event_kind(e.kind()), e.vehicle_id(), e.other_id(), e.distance(),
                              dds::describe(e));
    if (const auto kind = dds::from_msg(e.kind()); kind && is_collision(*kind)) {
      ++run.summary.collisions;
      spdlog::error("t={:.2f} {}", e.sim_time(), dds::describe(e));
    } else if (e.kind() == msg::EVENT_FAILSAFE_ENTER) {
      ++run.summary.failsafe_events;
      spdlog::warn("t={:.2f} {}", e.sim_time(), dds::describe(e));
    } else if (e.kind() == msg::EVENT_OUT_OF_BOUNDS) {
      ++run.summary.out_of_bounds_events;
      spdlog::warn("t={:.2f} {}", e.sim_time(), dds::describe(e));
    } else {
      spdlog::info("t={:.2f} {}", e.sim_time(), dds::describe(e));
    }
  }
  run.events.clear();
}

void GroundStationNode::handle_statuses(Recording& run) {
  for (const auto& s : run.statuses) {
    ++run.summary.status_samples;
    run.recorder.record_status(s.sim_time(), s.vehicle_id(), Vec2(s.force().x(), s.force().y()), s.thrust(),
                               s.tau_theta(), s.tau_phi(), s.tau_psi(), s.loop_period(), s.state_age(), s.overruns(),
                               s.neighbours_lost(), s.failsafe_hold());
  }
  run.statuses.clear();
}

void GroundStationNode::handle_states(Recording& run) {
  RunSummary& summary = run.summary;
  const RecordOptions& opt = run.options;
  for (const auto& s : run.states) {
    if (s.world_epoch() != run.epoch) {
      if (run.epoch != 0) spdlog::warn("simulator restarted (new world epoch): tick counting restarts");
      run.epoch = s.world_epoch();
      run.last_tick.reset();
    }
    if (run.last_tick && s.tick() <= *run.last_tick) continue;  // retransmission or reordering
    if (run.last_tick && s.tick() > *run.last_tick + 1) summary.state_ticks_missed += s.tick() - *run.last_tick - 1;
    // A lockstep run starts at tick 0 for us (the simulator waits for its
    // readers); a recorder that joined later is complete from its first tick.
    if (!run.last_tick && s.lockstep() && summary.state_samples == 0) summary.late_start_ticks = s.tick();
    run.last_tick = s.tick();
    run.last_state_wall = Clock::now();
    if (summary.start_time < 0) summary.start_time = s.sim_time();
    summary.clock = s.lockstep() ? "lockstep" : "realtime";
    ++summary.state_samples;
    note_pace(run, s);
    const auto vehicles = dds::snapshots_from_msg(s);
    run.recorder.record_states(s.sim_time(), vehicles);
    summary.states_digest.add(s.sim_time(), vehicles);
    std::map<VehicleId, Eigen::Vector3d> positions;
    for (const auto& v : vehicles) positions[v.id] = v.state.position;
    const Mission& mission = run.mission;
    const FormationMetrics m = compute_metrics(positions, mission.formation, mission.goal, mission.obstacles);
    run.recorder.record_errors(s.sim_time(), m);
    const bool settled = summary.update(s.sim_time(), m);
    summary.final_goal = mission.goal;
    summary.end_time = run.last_time = s.sim_time();
    summary.final_positions.assign(positions.begin(), positions.end());
    if (!opt.quiet && s.sim_time() + kTimeEpsilon_s >= run.next_live) {
      run.next_live = s.sim_time() + opt.live_interval_s;
      std::cout << fmt::format("{}  max pair error {:7.4f} m  rms {:7.4f} m  goal error {:7.4f} m  min sep {:6.3f} m",
                               run.progress.line(s.sim_time()), m.max_error, m.rms_error, m.goal_error,
                               m.min_separation)
                << std::endl;
    }
    if (opt.until_settled && settled && scenario_.timeline_done_at(s.sim_time())) {
      summary.end_reason = "settled";
      run.done = true;
      break;
    }
    if (opt.duration_s > 0 && s.sim_time() >= opt.duration_s - kTimeEpsilon_s) {
      summary.end_reason = "duration reached";
      if (opt.until_settled) run.exit_code = code(ExitCode::kNotSettled);
      run.done = true;
      break;
    }
  }
  run.states.clear();
}

// The simulator's pace: a realtime simulator that cannot keep up slips
// (its real-time factor drops below 1); say so live, and in summary.json.
void GroundStationNode::note_pace(Recording& run, const msg::SwarmState& s) {
  RunSummary& summary = run.summary;
  if (summary.state_samples == 1 || run.first_wall_ns == 0) {
    run.first_sim_time = s.sim_time();
    run.first_wall_ns = s.wall_stamp_ns();
  } else if (s.wall_stamp_ns() > run.first_wall_ns) {
    summary.real_time_factor = (s.sim_time() - run.first_sim_time) / (static_cast<double>(s.wall_stamp_ns() - run.first_wall_ns) * 1e-9);
  }
  if (s.real_time_factor() > 0 && (summary.real_time_factor_min_1s < 0 || s.real_time_factor() < summary.real_time_factor_min_1s))
    summary.real_time_factor_min_1s = s.real_time_factor();
  summary.late_ticks = s.late_ticks();
  if (s.slow_windows() > summary.slow_windows && s.sim_time() >= run.next_slow_note) {
    run.next_slow_note = s.sim_time() + run.options.live_interval_s;
    if (!run.options.quiet)
      std::cout << fmt::format("t={:7.2f} s  WARNING simulator slower than real time: factor {:.2f} over the last second, "
                               "{} late ticks (simulated time slips)", s.sim_time(), s.real_time_factor(), s.late_ticks())
                << std::endl;
    spdlog::warn("t={:.2f} simulator slower than real time: factor {:.2f}, {} late ticks", s.sim_time(),
                 s.real_time_factor(), s.late_ticks());
  }
  summary.slow_windows = s.slow_windows();
}

void GroundStationNode::check_idle_timeout(Recording& run) {
  // Counted from the last state, and before the first one from the start: a
  // recorder started on an empty domain ends too. A simulator that is there
  // but still waits for its agents before tick 0 does not count as idle.
  const double timeout = run.options.idle_timeout_s;
  if (run.summary.state_samples == 0 && batch_reader_->matched() > 0) run.last_state_wall = Clock::now();
  if (timeout <= 0 || std::chrono::duration<double>(Clock::now() - run.last_state_wall).count() <= timeout) return;
  run.summary.end_reason = fmt::format("no states for {} s", timeout);
  if (run.summary.state_samples == 0) spdlog::warn("no swarm state received in {} s: is sim_world running on this domain?", timeout);
  run.exit_code = code(run.options.until_settled ? ExitCode::kNotSettled : ExitCode::kOk);
  run.done = true;
}

int GroundStationNode::record(const RecordOptions& opt, const std::atomic<bool>& stop) {
  ack_writer_ = std::make_unique<dds::Writer<msg::RecorderAck, msg::RecorderAckPubSubType>>(
      *participant_, msg::kTopicRecorderAck, msg::kQosStreamWriter);
  batch_reader_ = std::make_unique<dds::Reader<msg::SwarmStateBatch, msg::SwarmStateBatchPubSubType>>(
      *participant_, msg::kTopicStateBatch, msg::kQosBatchReader,
      [this](const msg::SwarmStateBatch& b, const dds::fdds::SampleInfo&) { on_batch(b); });
  status_reader_ = std::make_unique<dds::Reader<msg::AgentStatus, msg::AgentStatusPubSubType>>(
      *participant_, msg::kTopicAgentStatus, msg::kQosRecordReader,
      [this](const msg::AgentStatus& s, const dds::fdds::SampleInfo&) { on_status(s); });
  event_reader_ = std::make_unique<dds::Reader<msg::WorldEvent, msg::WorldEventPubSubType>>(
      *participant_, msg::kTopicWorldEvent, msg::kQosEventReader,
      [this](const msg::WorldEvent& e, const dds::fdds::SampleInfo&) { on_event(e); });
  const auto started = Clock::now();
  adopt_or_publish_mission(opt, stop);

  const std::string dir = opt.run_dir.empty() ? default_run_dir(opt.out_base, scenario_.name) : opt.run_dir;
  Recording run(opt, dir, scenario_, mission_listener_->mission());
  spdlog::info("recording to {}", run.recorder.directory());
  std::cout << "run directory: " << run.recorder.directory() << std::endl;
  run.summary.scenario = scenario_.name;
  run.summary.start_time = -1;
  run.summary.end_reason = "stopped (signal)";
  run.last_state_wall = started;

  while (!run.done && !stop.load()) {
    const bool arrived = drain(run);
    handle_mission(run);
    handle_events(run);
    handle_statuses(run);
    handle_states(run);
    run.recorder.flush_if_due(run.summary);
    if (run.done) break;
    check_idle_timeout(run);
    if (!arrived) std::this_thread::sleep_for(kIdlePoll);
  }
  RunSummary& summary = run.summary;
  if (summary.start_time < 0) summary.start_time = 0;
  summary.complete = summary.state_samples > 0 && summary.state_ticks_missed == 0;
  if (summary.clock == "lockstep" && summary.state_ticks_missed > 0) {
    // Lockstep promises every tick: metrics from a record with holes are not
    // that run's, so say so in the exit code, not only in summary.json.
    spdlog::error("lockstep record incomplete: {} ticks missing after the first one received", summary.state_ticks_missed);
    run.exit_code = code(ExitCode::kIncompleteRecord);
  }
  run.recorder.flush(summary);
  run.recorder.write_summary(summary, true);
  if (!opt.quiet) std::cout << summary_table(summary) << std::flush;
  spdlog::info("summary written to {}/summary.json", run.recorder.directory());
  return run.exit_code;
}

}  // namespace swarm
