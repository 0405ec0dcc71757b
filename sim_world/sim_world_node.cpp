#include "sim_world/sim_world_node.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <random>
#include <thread>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "core/constants.hpp"
#include "dds/translators.hpp"
#include "process/provenance.hpp"
#include "swarm_msgs/topics.hpp"

namespace swarm {
namespace {

// Start barrier: how often the matches are looked at, and how long the
// readers get to match us back once every agent matched (each side discovers
// the other on its own; a reader not yet matched drops the first samples).
constexpr auto kStartPollPeriod = std::chrono::milliseconds(5);
constexpr auto kMatchBackSettle = std::chrono::milliseconds(250);

using Clock = SimWorldNode::Clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

}  // namespace

SimWorldNode::SimWorldNode(const Scenario& scenario, const SimOptions& options,
                           const dds::ParticipantOptions& dds_options)
    : scenario_(scenario),
      options_(options),
      keeper_(scenario_),
      world_(initial_world(scenario_, keeper_.mission())),
      inbox_(scenario_.vehicle_ids()),
      barrier_(scenario_.vehicle_ids(), msg::kRecorderWindowTicks),
      pacer_(scenario_.world.tick_period(), options_.realtime_factor, options_.clock == ClockMode::kRealtime) {
  epoch_ = std::random_device{}();

  // The state faults act in the view builder, per link j -> i on neighbour
  // entries; the command faults here, on the actuation path.
  if (options_.clock == ClockMode::kLockstep && (options_.state_faults.enabled() || options_.command_faults.enabled()))
    faults_ = std::make_unique<SimulatedTimeFaults>(LinkFaultSpec{}, options_.command_faults, scenario_.vehicle_ids(),
                                                    scenario_.world.tick_period());
  participant_ = std::make_unique<dds::Participant>(dds_options);
  views_ = std::make_unique<ViewPublisher>(
      *participant_, scenario_, options_.clock == ClockMode::kLockstep ? options_.state_faults : LinkFaultSpec{});
  state_writer_ = std::make_unique<dds::Writer<msg::SwarmState, msg::SwarmStatePubSubType>>(
      *participant_, msg::kTopicSwarmState, msg::kQosStreamWriter);
  batch_writer_ = std::make_unique<dds::Writer<msg::SwarmStateBatch, msg::SwarmStateBatchPubSubType>>(
      *participant_, msg::kTopicStateBatch, msg::kQosBatchWriter);
  batch_msg_.world_epoch(epoch_);
  batch_msg_.states().reserve(msg::kStateBatchTicks);
  event_writer_ = std::make_unique<dds::Writer<msg::WorldEvent, msg::WorldEventPubSubType>>(
      *participant_, msg::kTopicWorldEvent, msg::kQosEventWriter);
  info_writer_ = std::make_unique<dds::Writer<msg::WorldInfo, msg::WorldInfoPubSubType>>(
      *participant_, msg::kTopicWorldInfo, msg::kQosMissionWriter);
  {
    msg::WorldInfo info;
    info.scenario(scenario_.name.substr(0, 64));
    info.world_epoch(epoch_);
    info.vehicle_ids(scenario_.vehicle_ids());
    const auto& l = scenario_.world.limits;
    info.x_min(l.x_min); info.x_max(l.x_max); info.y_min(l.y_min); info.y_max(l.y_max); info.z_min(l.z_min); info.z_max(l.z_max);
    info.physics_rate_hz(scenario_.world.physics_rate_hz);
    info.state_rate_hz(scenario_.world.state_rate_hz);
    info.command_timeout(scenario_.world.command_timeout_s);
    info.lockstep(options_.clock == ClockMode::kLockstep);
    info_writer_->write(info);
  }
  // The mission's listener and mirror before any command reader: a command
  // can arrive while this constructor runs, and its callback mirrors the
  // mission (publish_pending_mission).
  mission_listener_ = std::make_unique<dds::MissionListener>(*participant_, scenario_.vehicle_ids(),
                                                             scenario_.world.limits);
  mission_mirror_ = std::make_unique<MissionMirror>(*participant_, keeper_.mission());
  // One reader per vehicle, on its command topic (idl/swarm.idl).
  for (const VehicleId id : inbox_.vehicles())
    command_readers_.push_back(std::make_unique<dds::Reader<msg::ControlCommand, msg::ControlCommandPubSubType>>(
        *participant_, msg::vehicle_command_topic(id), msg::kQosStreamReader,
        [this, id](const msg::ControlCommand& c, const dds::fdds::SampleInfo& info) {
          on_command(c, info.publication_handle, id);
        },
        [this](int) { commands_cv_.notify_all(); },
        [this, id](const dds::fdds::InstanceHandle_t& w, bool alive) { on_command_writer(w, alive, id); }));
  // Agent processes hosting several vehicles: one batch per process per tick.
  command_batch_reader_ = std::make_unique<dds::Reader<msg::CommandBatch, msg::CommandBatchPubSubType>>(
      *participant_, msg::kTopicCommandBatch, msg::kQosStreamReader,
      [this](const msg::CommandBatch& b, const dds::fdds::SampleInfo& info) { on_command_batch(b, info.publication_handle); },
      [this](int) { commands_cv_.notify_all(); },
      [this](const dds::fdds::InstanceHandle_t& w, bool alive) { on_command_writer(w, alive, 0); },
      msg::kCommandPartitionAll);
  if (options_.clock == ClockMode::kLockstep) {
    recorder_ack_reader_ = std::make_unique<dds::Reader<msg::RecorderAck, msg::RecorderAckPubSubType>>(
        *participant_, msg::kTopicRecorderAck, msg::kQosStreamReader,
        [this](const msg::RecorderAck& a, const dds::fdds::SampleInfo& info) { on_recorder_ack(a, info.publication_handle); },
        nullptr, [this](const dds::fdds::InstanceHandle_t& w, bool alive) { on_recorder_writer(w, alive); });
  }
}

SimWorldNode::~SimWorldNode() {
  // Readers first: their callbacks touch members declared after them.
  command_readers_.clear();
  command_batch_reader_.reset();
  recorder_ack_reader_.reset();
  mission_listener_.reset();
}

bool SimWorldNode::tick_answered_locked() {
  refresh_live_writers_locked();
  // The listeners count answers down from here and wake us at 0. A count that
  // is off (a writer's liveliness changed meanwhile) only costs a spurious
  // wake-up or waits for the liveliness callback, which always wakes us.
  return barrier_.answered(world_.tick, inbox_);
}

void SimWorldNode::declare_lost_locked() {
  refresh_live_writers_locked();
  const Barrier::Lost lost = barrier_.declare_lost(world_.tick, inbox_);
  for (int i = 0; i < lost.recorders; ++i)
    spdlog::warn("t={:.2f} a recorder did not acknowledge tick {} within {} s: continuing without it (its record "
                 "will have a hole)", world_.time, world_.tick, options_.answer_timeout_s);
  for (const VehicleId id : lost.agents) {
    spdlog::warn("t={:.2f} agent {} did not answer tick {} within {} s: lost, continuing without it", world_.time, id,
                 world_.tick, options_.answer_timeout_s);
    publish_agent_event(msg::EVENT_AGENT_LOST, id, world_.tick);
  }
}

bool SimWorldNode::wait_for_start(const std::atomic<bool>& stop) {
  const auto start = Clock::now();
  const std::size_t agents = inbox_.vehicles().size();
  double next_note = 2.0;
  while (!stop.load()) {
    std::vector<VehicleId> missing = vehicles_without_agent();
    for (const VehicleId id : views_->without_reader())  // its agent does not hear from us yet
      if (std::find(missing.begin(), missing.end(), id) == missing.end()) missing.push_back(id);
    std::sort(missing.begin(), missing.end());
    if (missing.empty() && state_readers() >= options_.min_state_readers) {
      spdlog::info("all {} agents matched, {} state readers: starting", agents, state_readers());
      // Matching is discovered by each side on its own: give the readers a
      // moment to match us back, or they drop the first samples.
      std::this_thread::sleep_for(kMatchBackSettle);
      return true;
    }
    // By id: deploy/run_host.sh maps them to hosts.
    const std::string ids = fmt::format("{}", fmt::join(missing, ","));
    const double waited = seconds_since(start);
    if (waited > options_.start_timeout_s) {
      spdlog::warn("start timeout ({} s): {} of {} agents missing{}{}, {} state readers (need {}); starting anyway",
                   options_.start_timeout_s, missing.size(), agents, missing.empty() ? "" : " (vehicles ",
                   missing.empty() ? "" : ids + ")", state_readers(), options_.min_state_readers);
      return true;
    }
    if (waited > next_note) {
      spdlog::info("waiting ({:.0f} s): agents of vehicles [{}] missing, {} state readers (need {})", waited, ids,
                   state_readers(), options_.min_state_readers);
      next_note += 5.0;
    }
    std::this_thread::sleep_for(kStartPollPeriod);
  }
  return false;
}

std::vector<VehicleId> SimWorldNode::vehicles_without_agent() {
  std::lock_guard<std::mutex> lock(mutex_);
  refresh_live_writers_locked();
  return barrier_.without_writer();
}

void SimWorldNode::sync_mission() {
  // Copy the mission out of the listener only when a revision moved (its
  // formation holds every edge: 342 at N = 100), not on every tick.
  std::optional<Mission> received;
  if (keeper_.is_news(mission_listener_->revisions())) received = mission_listener_->mission();
  const KeeperUpdate kept = keeper_.update(world_, received ? &*received : nullptr);
  for (const MissionNote& note : kept.notes) {
    if (note.refused) spdlog::warn("t={:.2f} {}", note.time, note.text);
    else spdlog::info("t={:.2f} {}", note.time, note.text);
  }
  if (kept.changed) mission_mirror_->stage(keeper_.mission());  // published once mutex_ is released
}

void SimWorldNode::publish_state() {
  state_msg_.tick(world_.tick);
  state_msg_.sim_time(world_.time);
  state_msg_.lockstep(options_.clock == ClockMode::kLockstep);
  state_msg_.world_epoch(epoch_);
  const MissionRevisions& revisions = keeper_.mission().revisions;
  state_msg_.formation_revision(revisions.formation);
  state_msg_.goal_revision(revisions.goal);
  state_msg_.obstacles_revision(revisions.obstacles);
  state_msg_.real_time_factor(pacer_.window_factor());
  state_msg_.late_ticks(pacer_.late_ticks());
  state_msg_.slow_windows(pacer_.slow_windows());
  snapshots_.resize(world_.vehicles.size());
  for (std::size_t i = 0; i < world_.vehicles.size(); ++i) {
    const SimVehicle& v = world_.vehicles[i];
    snapshots_[i] = {v.id, measured_state(world_, v, scenario_.world), v.mode};
  }
  auto& vehicles = state_msg_.vehicles();
  vehicles.resize(snapshots_.size());
  for (std::size_t i = 0; i < snapshots_.size(); ++i)
    vehicles[i] = dds::to_msg(snapshots_[i].id, snapshots_[i].state, snapshots_[i].mode);
  // The agents' views first: the lockstep tick waits for them, not for the stream.
  views_->publish(state_msg_, snapshots_, keeper_.mission());
  state_msg_.wall_stamp_ns(dds::wall_clock_ns());
  state_writer_->write(state_msg_);
  ++stats_.states_published;
  batch_msg_.states().push_back(state_msg_);
  if (batch_msg_.states().size() >= msg::kStateBatchTicks) flush_state_batch();
}

void SimWorldNode::flush_state_batch() {
  if (batch_msg_.states().empty()) return;
  batch_writer_->write(batch_msg_);
  batch_msg_.states().clear();
}

void SimWorldNode::publish_events(const std::vector<WorldEvent>& events) {
  for (const auto& e : events) {
    msg::WorldEvent m = dds::to_msg(e);
    event_writer_->write(m);
    const std::string text = dds::describe(m);
    if (is_collision(e.kind)) {
      ++stats_.collisions;
      spdlog::error("t={:.2f} {}", e.time, text);
    } else {
      spdlog::warn("t={:.2f} {}", e.time, text);
    }
  }
}

void SimWorldNode::publish_agent_event(msg::WorldEventKind kind, VehicleId id, std::uint64_t tick) {
  msg::WorldEvent m;
  m.kind(kind);
  m.sim_time(static_cast<double>(tick) * scenario_.world.tick_period());  // world_.time belongs to the loop thread
  m.vehicle_id(id);
  event_writer_->write(m);
}

bool SimWorldNode::advance_from_listener_locked() {
  // The count said "last answer"; the slots decide (a count that is off by a
  // liveliness change must not advance a tick some agent has not answered).
  if (!listeners_step_ || stop_->load() || world_.tick >= end_tick_ || !tick_answered_locked()) return false;
  lockstep_advance_locked();
  ++stats_.ticks_advanced_by_listener;
  // The tick thread takes over when the new tick awaits nothing (it advances)
  // or is the last one (it ends the run).
  return world_.tick < end_tick_ && barrier_.outstanding() > 0;
}

void SimWorldNode::lockstep_advance_locked() {
  apply_lockstep_commands();
  publish_events(advance_tick(world_, scenario_.world));
  current_tick_.store(world_.tick);
  pacer_.update_factor(Clock::now(), world_.time);
  sync_mission();
  publish_state();
  log_progress();
  tick_answered_locked();  // what the new tick awaits: the listeners count it down
}

void SimWorldNode::run_lockstep(const std::atomic<bool>& stop, std::uint64_t end_tick) {
  const auto retransmit = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options_.retransmit_s));
  const auto answer_timeout = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options_.answer_timeout_s));
  std::unique_lock<std::mutex> lock(mutex_);
  end_tick_ = end_tick;
  stop_ = &stop;
  sync_mission();
  publish_state();
  log_progress();
  listeners_step_ = true;
  // The mission mirror goes out with mutex_ released (publish_pending_mission).
  auto mirror_mission = [&] {
    lock.unlock();
    publish_pending_mission();
    lock.lock();
  };
  auto advance_and_mirror = [&] {
    lockstep_advance_locked();
    mirror_mission();
  };
  mirror_mission();
  std::uint64_t watched_tick = world_.tick;
  auto tick_start = Clock::now();
  auto next_retransmit = tick_start + retransmit;
  while (!stop.load() && world_.tick < end_tick) {
    if (world_.tick != watched_tick) {  // a listener advanced: watch the new tick
      watched_tick = world_.tick;
      tick_start = Clock::now();
      next_retransmit = tick_start + retransmit;
    }
    if (tick_answered_locked()) {
      advance_and_mirror();
      continue;
    }
    if (Clock::now() - tick_start > answer_timeout) {
      declare_lost_locked();
      advance_and_mirror();
      continue;
    }
    commands_cv_.wait_until(lock, std::min(next_retransmit, tick_start + answer_timeout));
    if (world_.tick == watched_tick && Clock::now() >= next_retransmit) {
      // Same tick, same content: lost-sample recovery, for the vehicles not answered.
      std::vector<VehicleId> unanswered;
      for (const VehicleId id : inbox_.vehicles())
        if (!inbox_.answers(id, world_.tick)) unanswered.push_back(id);
      views_->resend(unanswered);
      ++stats_.retransmissions;
      next_retransmit = Clock::now() + retransmit;
    }
  }
  listeners_step_ = false;
}

void SimWorldNode::apply_lockstep_commands() {
  for (const VehicleId id : inbox_.vehicles()) {
    const std::optional<ReceivedCommand> answer = inbox_.take_answer(id, world_.tick);
    if (!faults_) {
      if (answer) apply_command(world_, id, answer->input);
      continue;
    }
    // Simulated time: the answer to this tick takes effect when its delay
    // says, or never; until then the previous command is held.
    if (answer && answer->not_commanding) faults_->not_commanding(id);
    // Computed from the onboard state of this tick, so sent at its start (phase 0).
    else if (answer) faults_->send_command(id, world_.tick, 0.0, answer->input);
    if (const auto due = faults_->command_due(id, world_.tick)) apply_command(world_, id, *due);
  }
}

void SimWorldNode::apply_realtime_commands() {
  std::lock_guard<std::mutex> lock(mutex_);
  for (const VehicleId id : inbox_.vehicles())
    if (const std::optional<ReceivedCommand> command = inbox_.take_newest(id)) apply_command(world_, id, command->input);
}

void SimWorldNode::publish_pending_mission() { mission_mirror_->publish_staged(mutex_); }

// The last batches a recorder lags behind (up to the window in lockstep) are
// still in the reliable writer's history: deleting the writer now would lose
// them.
void SimWorldNode::wait_for_recorders_at_end() {
  const double timeout = options_.clock == ClockMode::kLockstep ? options_.answer_timeout_s : 2.0;
  if (!batch_writer_->wait_for_acknowledgments(timeout))
    spdlog::warn("a recorder has not acknowledged every state within {} s of the end: its record may end early",
                 timeout);
}

void SimWorldNode::log_progress() {
  if (world_.time + kTimeEpsilon_s < next_progress_) return;
  next_progress_ += options_.progress_interval_s;
  int active = 0, failsafe = 0;
  for (const auto& v : world_.vehicles) {
    active += v.mode == VehicleMode::kActive;
    failsafe += v.mode == VehicleMode::kFailsafe;
  }
  spdlog::info("{}  tick {} vehicles active {} failsafe {} states {} retransmits {} state readers {}",
               progress_.line(world_.time), world_.tick, active, failsafe, stats_.states_published, stats_.retransmissions,
               state_readers());
}

bool SimWorldNode::run(const std::atomic<bool>& stop) {
  spdlog::info("scenario '{}': {} vehicles, {} clock, physics {} Hz, states {} Hz, command timeout {} s",
               scenario_.name, scenario_.vehicles.size(),
               options_.clock == ClockMode::kLockstep ? "lockstep" : "realtime", scenario_.world.physics_rate_hz,
               scenario_.world.state_rate_hz, scenario_.world.command_timeout_s);
  if (faults_)
    spdlog::info("simulated-time faults: states {}, commands {}", options_.state_faults.to_string(),
                 options_.command_faults.to_string());
  if (!wait_for_start(stop)) return false;
  const auto wall_start = Clock::now();
  const double period = scenario_.world.tick_period();
  const auto end_tick = options_.duration_s > 0
                            ? static_cast<std::uint64_t>(std::llround(options_.duration_s / period))
                            : std::numeric_limits<std::uint64_t>::max();
  pacer_.start(Clock::now(), world_.time);
  if (options_.clock == ClockMode::kLockstep) run_lockstep(stop, end_tick);
  else run_realtime(stop, end_tick);
  flush_state_batch();
  if (!stop.load()) wait_for_recorders_at_end();
  report_end(seconds_since(wall_start));
  return true;
}

void SimWorldNode::run_realtime(const std::atomic<bool>& stop, std::uint64_t end_tick) {
  while (!stop.load() && world_.tick <= end_tick) {
    {
      std::lock_guard<std::mutex> lock(mutex_);  // the keeper and the mirror's stage are mutex_'s
      sync_mission();
    }
    publish_pending_mission();
    publish_state();
    log_progress();
    if (world_.tick == end_tick) break;
    pacer_.pace();
    apply_realtime_commands();
    publish_events(advance_tick(world_, scenario_.world));
    current_tick_.store(world_.tick);
    pacer_.update_factor(Clock::now(), world_.time);
  }
}

void SimWorldNode::report_end(double wall) {
  SimRunStats s;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    s = stats_;
    s.tick_wakeups_avoided = barrier_.wakeups_avoided();
    s.recorder_timeouts = barrier_.recorder_timeouts();
    s.count_commands(inbox_);
  }
  s.scenario = scenario_.name;
  s.clock = options_.clock == ClockMode::kLockstep ? "lockstep" : "realtime";
  s.sim_time_s = world_.time;
  s.wall_time_s = wall;
  if (!options_.stats_path.empty())
    s.provenance = provenance_json_in(std::filesystem::path(options_.stats_path).parent_path().string());
  s.count_pacing(pacer_);
  if (faults_) {
    LinkFaultCounters counters = faults_->counters();  // the command links (actuation path)
    counters.states_lost = views_->states_lost();       // the view builder's per-link network faults
    counters.neighbours_stale = views_->neighbours_stale();
    s.simulated_faults = SimRunStats::SimulatedFaults{options_.state_faults.to_string(),
                                                      options_.command_faults.to_string(), counters};
  }
  spdlog::info("end at t={:.2f} s after {:.2f} s wall ({:.2f}x real time, slowest 1 s window {:.2f}x); {} states, {} "
               "retransmits, {} late ticks ({:.2f} s slipped), {} collisions; sense-to-actuate latency p50 {:.3f} ms "
               "p99 {:.3f} ms",
               s.sim_time_s, wall, s.real_time_factor(), s.real_time_factor_min_1s, s.states_published,
               s.retransmissions, s.late_ticks, s.slipped_s, s.collisions, percentile(s.latencies_ms, 0.5),
               percentile(s.latencies_ms, 0.99));
  if (!options_.stats_path.empty()) write_stats(options_.stats_path, s);
}

}  // namespace swarm
