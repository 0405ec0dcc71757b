#include "sim_world/sim_world_node.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <thread>

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "dds/translators.hpp"
#include "process/pacing.hpp"
#include "process/provenance.hpp"
#include "swarm_msgs/topics.hpp"

namespace swarm {
namespace {

using Clock = SimWorldNode::Clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

double percentile(std::vector<float> v, double p) {
  if (v.empty()) return std::nan("");
  const auto k = static_cast<std::size_t>(std::clamp(p, 0.0, 1.0) * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

}  // namespace

SimWorldNode::SimWorldNode(const Scenario& scenario, const SimOptions& options,
                           const dds::ParticipantOptions& dds_options)
    : scenario_(scenario), options_(options), redeal_(scenario.redeal) {
  std::vector<std::pair<VehicleId, QuadState>> initial;
  for (const auto& v : scenario_.vehicles) initial.emplace_back(v.id, v.initial);
  world_ = make_world(initial, scenario_.world);
  mission_ = mission_from_scenario(scenario_);
  world_.obstacles = mission_.obstacles;
  epoch_ = std::random_device{}();
  for (const auto& v : scenario_.vehicles) commands_[v.id] = CommandSlot{};

  if (options_.clock == ClockMode::kLockstep && (options_.state_faults.enabled() || options_.command_faults.enabled()))
    faults_ = std::make_unique<SimulatedTimeFaults>(options_.state_faults, options_.command_faults,
                                                    scenario_.vehicle_ids(), scenario_.world.tick_period());
  participant_ = std::make_unique<dds::Participant>(dds_options);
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
  // One reader for every vehicle's commands (partition per vehicle, idl/swarm.idl).
  command_reader_ = std::make_unique<dds::Reader<msg::ControlCommand, msg::ControlCommandPubSubType>>(
      *participant_, msg::kTopicCommand, msg::kQosStreamReader,
      [this](const msg::ControlCommand& c, const dds::fdds::SampleInfo& info) { on_command(c, info.publication_handle); },
      [this](int) { commands_cv_.notify_all(); },
      [this](const dds::fdds::InstanceHandle_t& w, bool alive) { on_command_writer(w, alive, false); },
      msg::kCommandPartitionAll);
  // Agent processes hosting several vehicles: one batch per process per tick.
  command_batch_reader_ = std::make_unique<dds::Reader<msg::CommandBatch, msg::CommandBatchPubSubType>>(
      *participant_, msg::kTopicCommandBatch, msg::kQosStreamReader,
      [this](const msg::CommandBatch& b, const dds::fdds::SampleInfo& info) { on_command_batch(b, info.publication_handle); },
      [this](int) { commands_cv_.notify_all(); },
      [this](const dds::fdds::InstanceHandle_t& w, bool alive) { on_command_writer(w, alive, true); },
      msg::kCommandPartitionAll);
  if (options_.clock == ClockMode::kLockstep) {
    recorder_ack_reader_ = std::make_unique<dds::Reader<msg::RecorderAck, msg::RecorderAckPubSubType>>(
        *participant_, msg::kTopicRecorderAck, msg::kQosStreamReader,
        [this](const msg::RecorderAck& a, const dds::fdds::SampleInfo& info) { on_recorder_ack(a, info.publication_handle); },
        nullptr, [this](const dds::fdds::InstanceHandle_t& w, bool alive) { on_recorder_writer(w, alive); });
  }
  mission_listener_ = std::make_unique<dds::MissionListener>(*participant_, scenario_.vehicle_ids(),
                                                             scenario_.world.limits);
  mission_publisher_ = std::make_unique<dds::MissionPublisher>(*participant_);
  mission_publisher_->publish(mission_);
}

SimWorldNode::~SimWorldNode() {
  // Readers first: their callbacks touch members declared after them.
  command_reader_.reset();
  command_batch_reader_.reset();
  recorder_ack_reader_.reset();
  mission_listener_.reset();
}

void SimWorldNode::on_command(const msg::ControlCommand& c, const dds::fdds::InstanceHandle_t& writer) {
  const std::int64_t now = dds::wall_clock_ns();
  bool wake;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++command_samples_single_;
    wake = accept_command_locked(c, command_writer_locked(writer, false), now) && !advance_from_listener_locked();
  }
  publish_pending_mission();
  if (wake) commands_cv_.notify_all();
}

void SimWorldNode::on_command_batch(const msg::CommandBatch& batch, const dds::fdds::InstanceHandle_t& writer) {
  const std::int64_t now = dds::wall_clock_ns();
  bool wake = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++command_samples_batch_;
    const CommandWriter& w = command_writer_locked(writer, true);
    for (const auto& c : batch.commands()) wake = accept_command_locked(c, w, now) || wake;
    wake = wake && !advance_from_listener_locked();
  }
  publish_pending_mission();
  if (wake) commands_cv_.notify_all();  // once per batch
}

bool SimWorldNode::accept_command_locked(const msg::ControlCommand& c, const CommandWriter& writer,
                                         std::int64_t now) {
  auto it = commands_.find(c.vehicle_id());
  if (it == commands_.end()) return false;  // not one of ours
  // A command counts only from a writer in that vehicle's partition (the
  // layout access control permits per agent, idl/swarm.idl).
  if (std::find(writer.vehicles.begin(), writer.vehicles.end(), c.vehicle_id()) == writer.vehicles.end()) {
    if (!writer.resolved) {
      ++commands_unverified_;  // its discovery data is not here yet: dropped like a lost sample
    } else if (commands_foreign_++ == 0) {
      spdlog::warn("refusing a command for vehicle {} from a writer outside partition {}{} (further ones are "
                   "counted in the stats)", c.vehicle_id(), msg::kCommandPartitionPrefix, c.vehicle_id());
    }
    return false;
  }
  CommandSlot& slot = it->second;
  // A NaN or infinite input would make the vehicle's state non-finite for
  // good (and every neighbour's command with it): refuse it like a lost
  // sample, so a broken or hostile agent ends in failsafe, not in NaN.
  if (!(std::isfinite(c.thrust()) && std::isfinite(c.tau_theta()) && std::isfinite(c.tau_phi()) &&
        std::isfinite(c.tau_psi()))) {
    if (slot.rejected++ == 0)
      spdlog::warn("vehicle {}: refusing a command with a non-finite input (further ones are counted in the stats)",
                   c.vehicle_id());
    return false;
  }
  // Newest answer wins; a late duplicate of an older tick is ignored.
  if (slot.has_command && c.state_tick() < slot.latest.state_tick()) return false;
  slot.latest = c;
  slot.has_command = true;
  ++slot.received;
  // Back once it answers a state published since it was lost. Not "the
  // current tick": with every agent lost nothing is waited for, the ticks
  // race ahead and no answer could ever be that fresh.
  if (slot.lost && c.state_tick() > slot.lost_tick) {
    slot.lost = false;
    spdlog::info("agent {} answered again: rejoined", c.vehicle_id());
    publish_agent_event(msg::EVENT_AGENT_JOINED, c.vehicle_id(), c.state_tick());
  }
  if (latencies_ms_.size() < 2'000'000 && c.state_wall_stamp_ns() > 0)
    latencies_ms_.push_back(static_cast<float>(static_cast<double>(now - c.state_wall_stamp_ns()) * 1e-6));
  // Lockstep: wake the tick thread once per tick, when the last awaited
  // answer arrives, not once per command (each wake-up is a hand-off).
  return options_.clock == ClockMode::kLockstep && count_answer_locked(slot.counted_tick, c.state_tick());
}

const SimWorldNode::CommandWriter& SimWorldNode::command_writer_locked(const dds::fdds::InstanceHandle_t& writer,
                                                                       bool batch) {
  CommandWriter& w = command_writers_[writer];  // a sample may come before the match callback
  w.batch = w.batch || batch;
  if (!w.resolved) {
    if (const auto partitions = participant_->writer_partitions(writer)) {
      w.resolved = true;
      for (const auto& p : *partitions)
        if (const VehicleId v = msg::vehicle_of_command_partition(p)) w.vehicles.push_back(v);
      // A single command's writer belongs to exactly one vehicle, or to none;
      // a batch's to each vehicle whose partition it announced.
      if (!w.batch && w.vehicles.size() != 1) w.vehicles.clear();
    }
  }
  return w;
}

void SimWorldNode::on_command_writer(const dds::fdds::InstanceHandle_t& writer, bool alive, bool batch) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    CommandWriter& w = command_writers_[writer];  // matched / regained liveliness, or unmatched / lost it
    w.alive = alive;
    w.batch = w.batch || batch;
  }
  commands_cv_.notify_all();
}

void SimWorldNode::refresh_live_writers_locked() {
  for (auto& [id, slot] : commands_) slot.live_writer = false;
  for (auto& [handle, w] : command_writers_) {
    if (!w.alive) continue;
    for (const VehicleId id : command_writer_locked(handle, w.batch).vehicles)
      if (const auto it = commands_.find(id); it != commands_.end()) it->second.live_writer = true;
  }
}

bool SimWorldNode::count_answer_locked(std::uint64_t& counted_tick, std::uint64_t answered_tick) {
  const std::uint64_t tick = current_tick_.load();
  if (answered_tick != tick || counted_tick == tick + 1) return false;  // not this tick, or already counted
  counted_tick = tick + 1;  // + 1: 0 means "never counted"
  ++wakeups_avoided_;
  if (outstanding_ > 0 && --outstanding_ > 0) return false;
  --wakeups_avoided_;  // this one wakes it
  return true;
}

void SimWorldNode::on_recorder_ack(const msg::RecorderAck& a, const dds::fdds::InstanceHandle_t& recorder) {
  if (a.world_epoch() != epoch_) return;  // meant for an earlier simulator
  bool stepped = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    RecorderSlot& slot = recorders_.try_emplace(recorder, joining_recorder()).first->second;
    const bool was_behind = recorder_behind_locked(slot, current_tick_.load());
    if (!slot.acked_any || a.tick() > slot.tick) slot.tick = a.tick();
    slot.acked_any = true;
    if (slot.lost && !recorder_behind_locked(slot, current_tick_.load())) {
      slot.lost = false;
      spdlog::info("a recorder acknowledged again: waiting for it from tick {} on", a.tick());
    }
    // Only if the tick may have waited for this recorder (it lags the window
    // rarely; within the window an ack changes nothing): advance here, or
    // wake the tick thread.
    if (!was_behind || recorder_behind_locked(slot, current_tick_.load())) return;
    stepped = advance_from_listener_locked();
  }
  publish_pending_mission();
  if (stepped) return;
  commands_cv_.notify_all();
}

void SimWorldNode::on_recorder_writer(const dds::fdds::InstanceHandle_t& recorder, bool alive) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    // A new (or revived) recorder is waited for from the current tick on; one
    // that left or lost liveliness (killed, stopped) no longer holds the run.
    // Logged: a recorder that silently leaves the lockstep set is otherwise
    // visible only as holes in its record.
    if (alive) {
      if (recorders_.try_emplace(recorder, joining_recorder()).second)
        spdlog::info("a recorder joined at tick {}: waiting for its acknowledgements", current_tick_.load());
    } else if (recorders_.erase(recorder) > 0) {
      spdlog::info("a recorder left or lost liveliness at tick {}: no longer waited for", current_tick_.load());
    }
  }
  commands_cv_.notify_all();
}

// A recorder holds the run back only once it lags more than the window
// (idl/swarm.idl, kTopicRecorderAck): it acknowledges the last tick of every
// batch, and reliability brings it every batch.
bool SimWorldNode::recorder_behind_locked(const RecorderSlot& slot, std::uint64_t tick) {
  return (slot.acked_any ? slot.tick : slot.joined_tick) + msg::kRecorderWindowTicks < tick;
}

bool SimWorldNode::tick_answered_locked() {
  int outstanding = 0;
  refresh_live_writers_locked();
  for (const auto& [id, slot] : commands_) {
    const bool live = slot.live_writer && !slot.lost;
    if (live && !(slot.has_command && slot.latest.state_tick() == world_.tick)) ++outstanding;
  }
  for (const auto& [handle, slot] : recorders_)
    if (!slot.lost && recorder_behind_locked(slot, world_.tick)) ++outstanding;
  // The listeners count answers down from here and wake us at 0. A count that
  // is off (a writer's liveliness changed meanwhile) only costs a spurious
  // wake-up or waits for the liveliness callback, which always wakes us.
  outstanding_ = outstanding;
  return outstanding == 0;
}

bool SimWorldNode::wait_for_start(const std::atomic<bool>& stop) {
  const auto start = Clock::now();
  auto ready = [&] {
    std::lock_guard<std::mutex> lock(mutex_);
    refresh_live_writers_locked();
    for (const auto& [id, slot] : commands_)
      if (!slot.live_writer) return false;
    return state_readers() >= options_.min_state_readers;
  };
  double next_note = 2.0;
  while (!stop.load()) {
    if (ready()) {
      spdlog::info("all {} agents matched, {} state readers: starting", commands_.size(), state_readers());
      // Matching is discovered by each side on its own: give the readers a
      // moment to match us back, or they drop the first samples.
      std::this_thread::sleep_for(std::chrono::milliseconds(250));
      return true;
    }
    const double waited = seconds_since(start);
    // Which vehicles have no agent yet (by id: deploy/run_host.sh maps them to hosts).
    auto missing_ids = [&] {
      std::lock_guard<std::mutex> lock(mutex_);
      std::string ids;
      int n = 0;
      for (const auto& v : scenario_.vehicles)
        if (!commands_.at(v.id).live_writer) ids += (n++ ? "," : "") + std::to_string(v.id);
      return std::make_pair(n, ids);
    };
    if (waited > options_.start_timeout_s) {
      const auto [missing, ids] = missing_ids();
      spdlog::warn("start timeout ({} s): {} of {} agents missing{}{}, {} state readers (need {}); starting anyway",
                   options_.start_timeout_s, missing, commands_.size(), missing ? " (vehicles " : "",
                   missing ? ids + ")" : "", state_readers(), options_.min_state_readers);
      return true;
    }
    if (waited > next_note) {
      const auto [missing, ids] = missing_ids();
      spdlog::info("waiting ({:.0f} s): agents of vehicles [{}] missing, {} state readers (need {})", waited, ids,
                   state_readers(), options_.min_state_readers);
      next_note += 5.0;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

void SimWorldNode::sync_mission() {
  bool changed = false;
  // Copy the mission out of the listener only when a revision moved (its
  // formation holds every edge: 342 at N = 100), not on every tick.
  const MissionRevisions seen = mission_listener_->revisions();
  const bool news = seen.formation > mission_.revisions.formation || seen.goal > mission_.revisions.goal ||
                    seen.obstacles > mission_.revisions.obstacles;
  const Mission received = news ? mission_listener_->mission() : Mission{};
  if (news && received.revisions.formation > mission_.revisions.formation) {
    mission_.formation = received.formation;
    mission_.revisions.formation = received.revisions.formation;
    changed = true;
  }
  if (news && received.revisions.goal > mission_.revisions.goal) {
    mission_.goal = received.goal;
    mission_.revisions.goal = received.revisions.goal;
    changed = true;
  }
  if (news && received.revisions.obstacles > mission_.revisions.obstacles) {
    mission_.obstacles = received.obstacles;
    mission_.revisions.obstacles = received.revisions.obstacles;
    changed = true;
  }
  while (next_timeline_event_ < scenario_.timeline.size() &&
         scenario_.timeline[next_timeline_event_].time <= world_.time + 1e-9) {
    const auto& event = scenario_.timeline[next_timeline_event_++];
    std::vector<std::pair<VehicleId, Vec2>> planar;
    for (const auto& v : world_.vehicles) planar.emplace_back(v.id, v.state.position.head<2>());
    const auto problems = apply_event(mission_, event, scenario_.world.limits, scenario_.vehicle_ids(), planar);
    if (problems.empty()) {
      spdlog::info("t={:.2f} timeline: {}", world_.time, describe(event));
      changed = true;
    } else {
      spdlog::warn("t={:.2f} timeline event rejected ({}): {}", world_.time, describe(event), problems.front());
    }
  }
  if (changed) redeal_.restart(world_.time);
  // Positions only on the ticks the watch looks at (once per simulated second).
  std::vector<std::pair<VehicleId, Vec2>> planar;
  if (redeal_.due(world_.time))
    for (const auto& v : world_.vehicles) planar.emplace_back(v.id, v.state.position.head<2>());
  if (auto next = redeal_.update(world_.time, mission_.formation, planar)) {
    const bool densified = next->edges.size() != mission_.formation.edges.size();
    const double before = max_pair_error(mission_.formation, planar);
    mission_.formation = std::move(*next);
    ++mission_.revisions.formation;
    spdlog::info("t={:.2f} formation stalled at max pair error {:.3f} m: {} (formation revision {}, now {:.3f} m)",
                 world_.time, before, densified ? "every pair bound at the shape's distances" : "points dealt again from where the vehicles are",
                 mission_.revisions.formation, max_pair_error(mission_.formation, planar));
    changed = true;
  }
  if (changed) {
    world_.obstacles = mission_.obstacles;
    // Keeper: late joiners get the newest revision from us. Published by
    // publish_pending_mission() once mutex_ is released: in lockstep this
    // runs under mutex_ on a DDS listener thread, and Fast DDS delivers the
    // sample to our own mission readers under its participant's lock, which
    // its matching callbacks hold while they take mutex_ (a lock-order
    // inversion ThreadSanitizer reported).
    pending_mission_ = mission_;
    mission_pending_.store(true);
  }
}

void SimWorldNode::publish_state() {
  state_msg_.tick(world_.tick);
  state_msg_.sim_time(world_.time);
  state_msg_.lockstep(options_.clock == ClockMode::kLockstep);
  state_msg_.world_epoch(epoch_);
  state_msg_.formation_revision(mission_.revisions.formation);
  state_msg_.goal_revision(mission_.revisions.goal);
  state_msg_.obstacles_revision(mission_.revisions.obstacles);
  state_msg_.real_time_factor(window_factor_);
  state_msg_.late_ticks(late_ticks_);
  state_msg_.slow_windows(slow_windows_);
  auto& vehicles = state_msg_.vehicles();
  vehicles.resize(world_.vehicles.size());
  for (std::size_t i = 0; i < world_.vehicles.size(); ++i) {
    const SimVehicle& v = world_.vehicles[i];
    vehicles[i] = dds::to_msg(v.id, measured_state(world_, v, scenario_.world), v.mode);
  }
  if (faults_) {
    // What each agent receives this tick; the sample's `vehicles` stay the truth.
    auto& views = state_msg_.views();
    views.resize(world_.vehicles.size());
    for (std::size_t i = 0; i < world_.vehicles.size(); ++i) {
      const VehicleId id = world_.vehicles[i].id;
      const StateView view = faults_->publish_state(id, world_.tick);
      views[i].vehicle_id(id);
      views[i].has_state(view.has_state);
      views[i].state_tick(view.tick);
      views[i].fresh(view.fresh);
      view_phase_[id] = view.fresh ? view.phase : 0.0;
    }
  }
  state_msg_.wall_stamp_ns(dds::wall_clock_ns());
  state_writer_->write(state_msg_);
  ++states_published_;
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
    if (e.kind == WorldEventKind::kCollisionVehicles || e.kind == WorldEventKind::kCollisionObstacle ||
        e.kind == WorldEventKind::kGroundImpact) {
      ++collisions_;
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
  ++listener_steps_;
  // The tick thread takes over when the new tick awaits nothing (it advances)
  // or is the last one (it ends the run).
  return world_.tick < end_tick_ && outstanding_ > 0;
}

void SimWorldNode::lockstep_advance_locked() {
  apply_lockstep_commands();
  publish_events(advance_tick(world_, scenario_.world));
  current_tick_.store(world_.tick);
  update_real_time_factor();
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
      for (auto& [handle, slot] : recorders_) {
        if (!slot.lost && recorder_behind_locked(slot, world_.tick)) {
          slot.lost = true;
          ++recorder_timeouts_;
          spdlog::warn("t={:.2f} a recorder did not acknowledge tick {} within {} s: continuing without it (its "
                       "record will have a hole)", world_.time, world_.tick, options_.answer_timeout_s);
        }
      }
      refresh_live_writers_locked();
      for (auto& [id, slot] : commands_) {
        if (!slot.lost && !(slot.has_command && slot.latest.state_tick() == world_.tick) && slot.live_writer) {
          slot.lost = true;
          slot.lost_tick = world_.tick;
          spdlog::warn("t={:.2f} agent {} did not answer tick {} within {} s: lost, continuing without it",
                       world_.time, id, world_.tick, options_.answer_timeout_s);
          publish_agent_event(msg::EVENT_AGENT_LOST, id, world_.tick);
        }
      }
      advance_and_mirror();
      continue;
    }
    commands_cv_.wait_until(lock, std::min(next_retransmit, tick_start + answer_timeout));
    if (world_.tick == watched_tick && Clock::now() >= next_retransmit) {
      state_msg_.wall_stamp_ns(dds::wall_clock_ns());
      state_writer_->write(state_msg_);  // same tick, same content: lost-sample recovery
      ++retransmissions_;
      next_retransmit = Clock::now() + retransmit;
    }
  }
  listeners_step_ = false;
}

void SimWorldNode::apply_lockstep_commands() {
  for (auto& [id, slot] : commands_) {
    const bool answered = slot.has_command && slot.latest.state_tick() == world_.tick &&
                          !(slot.applied_any && slot.applied_sequence == slot.latest.sequence_number());
    if (answered) {
      slot.applied_sequence = slot.latest.sequence_number();
      slot.applied_any = true;
    }
    if (!faults_) {
      if (answered) apply_command(world_, id, dds::from_msg(slot.latest));
      continue;
    }
    // Simulated time: the answer to this tick takes effect when its delay
    // says, or never; until then the previous command is held.
    if (answered && slot.latest.not_commanding()) faults_->not_commanding(id);
    else if (answered) faults_->send_command(id, world_.tick, view_phase_[id], dds::from_msg(slot.latest));
    if (const auto due = faults_->command_due(id, world_.tick)) apply_command(world_, id, *due);
  }
}

void SimWorldNode::apply_realtime_commands() {
  std::lock_guard<std::mutex> lock(mutex_);
  for (auto& [id, slot] : commands_) {
    if (!slot.has_command) continue;
    if (slot.applied_any && slot.applied_sequence == slot.latest.sequence_number()) continue;  // nothing new
    if (slot.latest.not_commanding()) continue;
    apply_command(world_, id, dds::from_msg(slot.latest));
    slot.applied_sequence = slot.latest.sequence_number();
    slot.applied_any = true;
  }
}

// Realtime pacing on absolute deadlines. A tick that starts more than one
// period late moves the schedule to now: simulated time slips behind the
// wall clock (the factor drops below 1, as in Gazebo) instead of the missed
// ticks running back to back. A burst would advance simulated time in
// milliseconds of wall time, so every command would look stale in simulated
// time and every vehicle would enter failsafe at once (issue 9: a 0.8 s stall
// did exactly that); and agents would see their latency grow in simulated time.
// The sleep is absolute (clock_nanosleep TIMER_ABSTIME, process/pacing.hpp):
// std::this_thread::sleep_until sleeps (deadline - now) relatively, and a
// preemption between the two moves the tick by its length.
void SimWorldNode::pace_realtime(Clock::time_point& next_wall, Clock::duration wall_period) {
  next_wall += wall_period;
  process::sleep_until(next_wall);
  const auto now = Clock::now();
  const auto late = now - next_wall;
  behind_run_ = late > wall_period / 2 ? behind_run_ + 1 : 0;
  longest_burst_ = std::max(longest_burst_, behind_run_);
  if (late > wall_period) {
    ++late_ticks_;
    slipped_s_ += std::chrono::duration<double>(late).count();
    next_wall = now;
  }
}

// The last batches a recorder lags behind (up to the window in lockstep) are
// still in the reliable writer's history: deleting the writer now would lose
// them.
void SimWorldNode::publish_pending_mission() {
  if (!mission_pending_.load()) return;  // the common case, once per command: no lock
  std::lock_guard<std::mutex> publishing(mission_publish_mutex_);  // in revision order: take and publish as one
  std::optional<Mission> m;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    m.swap(pending_mission_);
    mission_pending_.store(false);
  }
  if (m) mission_publisher_->publish(*m);
}

void SimWorldNode::wait_for_recorders_at_end() {
  const double timeout = options_.clock == ClockMode::kLockstep ? options_.answer_timeout_s : 2.0;
  if (!batch_writer_->wait_for_acknowledgments(timeout))
    spdlog::warn("a recorder has not acknowledged every state within {} s of the end: its record may end early",
                 timeout);
}

void SimWorldNode::update_real_time_factor() {
  const auto now = Clock::now();
  const double wall = std::chrono::duration<double>(now - window_start_wall_).count();
  if (wall < 1.0) return;
  window_factor_ = (world_.time - window_start_sim_) / wall;
  if (!(min_window_factor_ <= window_factor_)) min_window_factor_ = window_factor_;
  window_start_wall_ = now;
  window_start_sim_ = world_.time;
  if (options_.clock != ClockMode::kRealtime || window_factor_ >= kSlowFactor * options_.realtime_factor) return;
  ++slow_windows_;
  if (slow_windows_ == 1 || now - last_slow_warning_ > std::chrono::seconds(10)) {
    spdlog::warn("t={:.2f} simulator slower than real time: factor {:.2f} over the last {:.1f} s (asked {:.2f}); {} "
                 "late ticks, {:.2f} s slipped so far. Simulated time slips (no catch-up burst); the machine is "
                 "overloaded",
                 world_.time, window_factor_, wall, options_.realtime_factor, late_ticks_, slipped_s_);
    last_slow_warning_ = now;
  }
}

void SimWorldNode::log_progress() {
  if (world_.time + 1e-9 < next_progress_) return;
  next_progress_ += options_.progress_interval_s;
  int active = 0, failsafe = 0;
  for (const auto& v : world_.vehicles) {
    active += v.mode == VehicleMode::kActive;
    failsafe += v.mode == VehicleMode::kFailsafe;
  }
  spdlog::info("{}  tick {} vehicles active {} failsafe {} states {} retransmits {} state readers {}",
               progress_.line(world_.time), world_.tick, active, failsafe, states_published_, retransmissions_,
               state_readers());
}

int SimWorldNode::run(const std::atomic<bool>& stop) {
  spdlog::info("scenario '{}': {} vehicles, {} clock, physics {} Hz, states {} Hz, command timeout {} s",
               scenario_.name, scenario_.vehicles.size(),
               options_.clock == ClockMode::kLockstep ? "lockstep" : "realtime", scenario_.world.physics_rate_hz,
               scenario_.world.state_rate_hz, scenario_.world.command_timeout_s);
  if (faults_)
    spdlog::info("simulated-time faults: states {}, commands {}", options_.state_faults.to_string(),
                 options_.command_faults.to_string());
  if (!wait_for_start(stop)) return 130;
  const auto wall_start = Clock::now();
  const double period = scenario_.world.tick_period();
  const auto end_tick = options_.duration_s > 0
                            ? static_cast<std::uint64_t>(std::llround(options_.duration_s / period))
                            : std::numeric_limits<std::uint64_t>::max();
  auto next_wall = Clock::now();
  window_start_wall_ = next_wall;
  window_start_sim_ = world_.time;
  const auto wall_period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period / options_.realtime_factor));
  if (options_.clock == ClockMode::kLockstep) run_lockstep(stop, end_tick);
  while (options_.clock == ClockMode::kRealtime && !stop.load() && world_.tick <= end_tick) {
    {
      std::lock_guard<std::mutex> lock(mutex_);  // pending_mission_ is mutex_'s
      sync_mission();
    }
    publish_pending_mission();
    publish_state();
    log_progress();
    if (world_.tick == end_tick) break;
    pace_realtime(next_wall, wall_period);
    apply_realtime_commands();
    publish_events(advance_tick(world_, scenario_.world));
    current_tick_.store(world_.tick);
    update_real_time_factor();
  }
  flush_state_batch();
  if (!stop.load()) wait_for_recorders_at_end();
  const double wall = seconds_since(wall_start);
  std::vector<float> lat;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    lat = latencies_ms_;
  }
  spdlog::info("end at t={:.2f} s after {:.2f} s wall ({:.2f}x real time, slowest 1 s window {:.2f}x); {} states, {} "
               "retransmits, {} late ticks ({:.2f} s slipped), {} collisions; sense-to-actuate latency p50 {:.3f} ms "
               "p99 {:.3f} ms",
               world_.time, wall, wall > 0 ? world_.time / wall : 0.0, min_window_factor_, states_published_,
               retransmissions_, late_ticks_, slipped_s_, collisions_, percentile(lat, 0.5), percentile(lat, 0.99));
  if (!options_.stats_path.empty()) write_stats(wall);
  return 0;
}

void SimWorldNode::write_stats(double wall) const {
  using Json = nlohmann::ordered_json;
  auto number = [](double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); };
  std::lock_guard<std::mutex> lock(mutex_);
  const double max_latency =
      latencies_ms_.empty() ? std::nan("") : *std::max_element(latencies_ms_.begin(), latencies_ms_.end());
  Json o;
  o["scenario"] = scenario_.name;
  o["clock"] = options_.clock == ClockMode::kLockstep ? "lockstep" : "realtime";
  o["provenance"] = provenance_json_in(std::filesystem::path(options_.stats_path).parent_path().string());
  o["sim_time_s"] = world_.time;
  o["wall_time_s"] = wall;
  o["speed_factor"] = number(wall > 0 ? world_.time / wall : 0);
  o["states_published"] = states_published_;
  o["retransmissions"] = retransmissions_;
  o["tick_wakeups_avoided"] = wakeups_avoided_;
  o["ticks_advanced_by_listener"] = listener_steps_;  // lockstep: no hand-off to the tick thread
  o["recorder_timeouts"] = recorder_timeouts_;
  o["real_time_factor"] = number(wall > 0 ? world_.time / wall : 0);
  o["real_time_factor_min_1s"] = number(min_window_factor_);
  o["slow_windows"] = slow_windows_;
  o["late_ticks"] = late_ticks_;
  o["slipped_s"] = slipped_s_;
  o["longest_burst_ticks"] = longest_burst_;
  o["collisions"] = collisions_;
  o["latency_ms"] = {{"count", latencies_ms_.size()},
                     {"p50", number(percentile(latencies_ms_, 0.5))},
                     {"p99", number(percentile(latencies_ms_, 0.99))},
                     {"max", number(max_latency)}};
  Json received = Json::object(), refused = Json::object();
  for (const auto& [id, slot] : commands_) {
    received[std::to_string(id)] = slot.received;
    refused[std::to_string(id)] = slot.rejected;
  }
  o["commands_received"] = received;
  o["commands_refused"] = refused;
  o["commands_refused_foreign_partition"] = commands_foreign_;  // vehicle_id not its writer's partition
  o["commands_dropped_unverified"] = commands_unverified_;      // writer's partition not discovered yet
  // DDS samples taken: ControlCommands on swarm/command, CommandBatches on swarm/command_batch.
  o["command_samples"] = {{"single", command_samples_single_}, {"batch", command_samples_batch_}};
  if (faults_) {
    const LinkFaultCounters c = faults_->counters();
    o["simulated_faults"] = {{"state_faults", options_.state_faults.to_string()},
                             {"command_faults", options_.command_faults.to_string()},
                             {"states_lost", c.states_lost},
                             {"commands_sent", c.commands_sent},
                             {"commands_lost", c.commands_lost},
                             {"commands_applied", c.commands_applied},
                             {"answers_not_commanding", c.answers_not_commanding}};
  }
  std::ofstream out(options_.stats_path);
  if (!out) {
    spdlog::error("cannot write stats to {}", options_.stats_path);
    return;
  }
  out << o.dump(2) << "\n";
}

}  // namespace swarm
