#include "agents/agent_node.hpp"

#include <algorithm>
#include <chrono>
#include <sstream>
#include <thread>

#include <spdlog/spdlog.h>

#include "dds/translators.hpp"
#include "process/pacing.hpp"
#include "swarm_msgs/topics.hpp"

namespace swarm {
namespace {
// A lockstep agent waits for the next state this long at a time, so that it
// sees `stop` soon while no state comes.
constexpr std::chrono::milliseconds kLockstepStopPoll{50};

std::int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

std::vector<VehicleId> parse_id_list(const std::string& text) {
  std::vector<VehicleId> ids;
  std::stringstream ss(text);
  std::string part;
  auto number = [&](const std::string& s) {
    std::size_t used = 0;
    long v = -1;
    try { v = std::stol(s, &used); } catch (...) { used = 0; }
    if (used != s.size() || v < 1 || v > 1000000) throw std::invalid_argument("bad vehicle id '" + s + "' in '" + text + "'");
    return static_cast<VehicleId>(v);
  };
  while (std::getline(ss, part, ',')) {
    if (part.empty()) continue;
    const auto dash = part.find('-');
    if (dash == std::string::npos) {
      ids.push_back(number(part));
    } else {
      const VehicleId lo = number(part.substr(0, dash)), hi = number(part.substr(dash + 1));
      if (hi < lo) throw std::invalid_argument("empty id range '" + part + "'");
      for (VehicleId id = lo; id <= hi; ++id) ids.push_back(id);
    }
  }
  if (ids.empty()) throw std::invalid_argument("no vehicle ids in '" + text + "'");
  return ids;
}

AgentNode::AgentNode(const Scenario& scenario, const AgentOptions& options, const dds::ParticipantOptions& dds_options,
                     std::shared_ptr<const ControlLaw> law)
    : scenario_(scenario),
      options_(options),
      rate_hz_(options.rate_hz > 0 ? options.rate_hz : scenario.agent.rate_hz),
      input_timeout_s_(options.input_timeout_s > 0 ? options.input_timeout_s : scenario.agent.input_timeout_s),
      law_(law ? std::move(law) : std::shared_ptr<const ControlLaw>(make_law(scenario.controller))) {
  mission_.revisions = MissionRevisions{};  // none received yet
  if (const std::string problem = scenario_.unknown_vehicle(options_.ids); !problem.empty()) throw std::invalid_argument(problem);
  participant_ = std::make_unique<dds::Participant>(dds_options);
  status_writer_ = std::make_unique<dds::Writer<msg::AgentStatus, msg::AgentStatusPubSubType>>(
      *participant_, msg::kTopicAgentStatus, msg::kQosStreamWriter);
  agents_.resize(options_.ids.size());
  std::vector<std::string> partitions;
  for (std::size_t i = 0; i < agents_.size(); ++i) {
    agents_[i].id = options_.ids[i];
    partitions.push_back(msg::command_partition(agents_[i].id));
    if (options_.network_faults.enabled())
      agents_[i].network_faults = std::make_unique<NeighbourFaults>(
          options_.network_faults, agents_[i].id, scenario_.world.tick_period(), input_timeout_s_);
  }
  if (agents_.size() == 1) {
    agents_[0].writer = std::make_unique<dds::Writer<msg::ControlCommand, msg::ControlCommandPubSubType>>(
        *participant_, msg::vehicle_command_topic(agents_[0].id), msg::kQosVehicleWriter);
  } else {
    batch_writer_ = std::make_unique<dds::Writer<msg::CommandBatch, msg::CommandBatchPubSubType>>(
        *participant_, msg::kTopicCommandBatch, msg::kQosVehicleWriter, partitions);
    batch_.commands().reserve(agents_.size());
  }
  mission_listener_ = std::make_unique<dds::MissionListener>(*participant_, scenario_.vehicle_ids(), scenario_.world.limits,
                                                             [this] { state_cv_.notify_all(); });
  for (std::size_t i = 0; i < agents_.size(); ++i)
    agents_[i].view_reader = std::make_unique<dds::Reader<msg::VehicleView, msg::VehicleViewPubSubType>>(
        *participant_, msg::vehicle_view_topic(agents_[i].id), msg::kQosVehicleReader,
        [this, i](const msg::VehicleView& v, const dds::fdds::SampleInfo&) { on_view(i, v); });
}

AgentNode::~AgentNode() {
  for (auto& a : agents_) a.view_reader.reset();
  mission_listener_.reset();
}

bool AgentNode::frame_complete_locked(std::uint64_t& tick) const {
  for (const auto& a : agents_) {
    if (!a.has_view) return false;
    const msg::VehicleView& v = a.latest_view;
    const msg::VehicleView& first = agents_.front().latest_view;
    if (v.tick() != first.tick() || v.world_epoch() != first.world_epoch()) return false;
  }
  tick = agents_.front().latest_view.tick();
  return true;
}

void AgentNode::on_view(std::size_t index, const msg::VehicleView& s) {
  std::uint64_t serial;
  bool complete;
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    agents_[index].latest_view = s;
    agents_[index].has_view = true;
    has_state_ = true;
    lockstep_ = s.lockstep();
    serial = ++state_serial_;
    std::uint64_t tick;
    complete = frame_complete_locked(tick);
  }
  // Lockstep: answer right here on the DDS thread (saves a thread hand-off per
  // tick). If the loop thread is busy, or this tick needs a mission revision
  // not received yet, the loop thread answers instead (it may wait; we may not).
  // A grouped process acts once every hosted vehicle's view of the tick is
  // here (one CommandBatch per tick); until then a view is handled by waiting.
  if (s.lockstep()) {
    std::unique_lock<std::mutex> cycle(cycle_mutex_, std::try_to_lock);
    if (cycle.owns_lock() && (!complete || (take_frame() && lockstep_cycle(false)))) {
      std::lock_guard<std::mutex> lock(state_mutex_);
      handled_serial_ = std::max(handled_serial_, serial);
    }
  } else if (options_.sync_to_state && complete) {
    // Realtime, phase-locked to the state stream: run the cycle as the state
    // arrives (sense-to-actuate is then the compute time, not up to a period
    // of waiting), at most once per period; the deadline loop in run() is the
    // watchdog for states that stop or come late.
    const double since_last = static_cast<double>(steady_ns() - last_cycle_steady_ns_.load()) * 1e-9;
    if (since_last >= 0.5 / rate_hz_) {
      std::unique_lock<std::mutex> cycle(cycle_mutex_, std::try_to_lock);
      if (cycle.owns_lock()) realtime_cycle(dds::wall_clock_ns());
    }
  }
  state_cv_.notify_all();
}

void AgentNode::refresh_mission() {
  // Compare revisions rather than trust a change flag: the flag is raised after
  // the listener publishes the new revisions, so a cycle in between would run
  // one tick on the old mission and break lockstep determinism.
  if (mission_listener_->revisions() == mission_.revisions) return;
  Mission m;
  MissionRevisions r;
  mission_listener_->snapshot(m, r);
  if (r.formation != mission_.revisions.formation) {
    for (auto& a : agents_) a.formation = local_formation(m.formation, a.id, scenario_.controller.gain_normalisation, scenario_.controller.bending);
    spdlog::info("formation '{}' revision {} (leader {}, {} edges)", m.formation.name, r.formation, m.formation.leader,
                 m.formation.edges.size());
  }
  if (r.goal != mission_.revisions.goal) {
    if (m.goal) spdlog::info("goal ({:.2f}, {:.2f}) revision {}", m.goal->x(), m.goal->y(), r.goal);
    else spdlog::info("goal cleared, revision {}", r.goal);
  }
  if (r.obstacles != mission_.revisions.obstacles)
    spdlog::info("{} obstacles, revision {}", m.obstacles.size(), r.obstacles);
  mission_ = m;  // m.revisions == r: taken under one lock
}

void AgentNode::apply_network_faults(Agent& a) {
  // Each view passes through the links once, when a cycle first takes it (with
  // --sync state: as it arrives); every cycle then acts on what has arrived.
  const double now_s = static_cast<double>(steady_ns()) * 1e-9;
  if (!a.faults_received_any || a.view.tick > a.faults_received_tick) {
    a.network_faults->receive(now_s, a.view.tick, a.view.neighbours);
    a.faults_received_any = true;
    a.faults_received_tick = a.view.tick;
  }
  a.view.neighbours_stale += a.network_faults->act_on(now_s, a.view.neighbours);
}

void AgentNode::cycle(Agent& a, std::int64_t now_ns) {
  const msg::VehicleView& s = a.cycle_view;
  dds::from_msg(s, a.view);
  if (a.network_faults && !s.lockstep()) {
    apply_network_faults(a);
  } else if (a.network_faults && !a.faults_received_any) {
    spdlog::warn("--network-faults ignored: a lockstep simulator applies network faults itself (sim_world --state-faults)");
    a.faults_received_any = true;
  }
  view_vehicles(a.view, a.vehicles);
  const AgentCycleResult r = law_->compute({a.id, a.vehicles, a.formation, mission_.goal, mission_.obstacles});
  if (!r.self_found) return;  // the simulator does not know this vehicle (yet)
  if (a.holding) {
    spdlog::info("t={:.2f} inputs fresh again: resuming control", s.sim_time());
    a.holding = false;
  }
  msg::ControlCommand& c = a.last_command;
  c.vehicle_id(a.id);
  c.sequence_number(++a.sequence);
  c.state_tick(s.tick());
  c.state_wall_stamp_ns(s.wall_stamp_ns());
  c.not_commanding(false);
  dds::to_msg(r.command, c);
  a.command_pending = true;
  a.has_command = true;
  const double period = a.last_cycle_ns > 0 ? static_cast<double>(now_ns - a.last_cycle_ns) * 1e-9 : 0.0;
  a.last_cycle_ns = now_ns;
  if (options_.status_every > 0 && a.cycles++ % static_cast<std::uint64_t>(options_.status_every) == 0) {
    msg::AgentStatus& st = a.pending_status;  // every field below is set each time
    st.vehicle_id(a.id);
    st.state_tick(s.tick());
    st.sim_time(s.sim_time());
    st.force(dds::to_msg(r.forces.total));
    // The inter-vehicle part of F_i: pair forces, avoidance and the bending
    // term across straight rows (core/formation_bending.hpp).
    st.formation_force(dds::to_msg(Vec2(r.forces.formation + r.forces.avoidance + r.forces.bending)));
    st.goal_force(dds::to_msg(r.forces.goal));
    st.obstacle_force(dds::to_msg(r.forces.obstacle));
    st.thrust(r.command.thrust);
    st.tau_theta(r.command.tau_theta);
    st.tau_phi(r.command.tau_phi);
    st.tau_psi(r.command.tau_psi);
    std::vector<msg::FormationEdge>& errors = st.formation_errors();
    errors.clear();
    for (const auto& e : r.forces.errors) {
      if (errors.size() >= msg::kFormationErrorsMax) break;
      msg::FormationEdge m;
      m.id_i(a.id);
      m.id_j(e.neighbour);
      m.distance(e.error);
      errors.push_back(m);
    }
    st.loop_period(period);
    st.overruns(a.overruns);
    st.state_age(static_cast<double>(now_ns - s.wall_stamp_ns()) * 1e-9);
    st.neighbours_lost(r.neighbours_lost + a.view.neighbours_stale);
    st.samples_rejected(mission_listener_->rejected());
    st.failsafe_hold(false);
    a.status_pending = true;
  }
}

void AgentNode::send_pending() {
  if (batch_writer_) {
    auto& commands = batch_.commands();
    commands.clear();
    for (auto& a : agents_)
      if (a.command_pending) commands.push_back(a.last_command), a.command_pending = false;
    if (!commands.empty()) batch_writer_->write(batch_);
  } else {
    for (auto& a : agents_)
      if (a.command_pending) a.writer->write(a.last_command), a.command_pending = false;
  }
  for (auto& a : agents_)
    if (a.status_pending) status_writer_->write(a.pending_status), a.status_pending = false;
}

void AgentNode::publish_hold_status(Agent& a, const msg::VehicleView& last_state, std::int64_t now_ns) {
  if (!a.holding) {
    spdlog::warn("t={:.2f} no view fresher than {} s: not commanding (the simulator's failsafe holds the vehicle)",
                 sim_time_.load(), input_timeout_s_);
    a.holding = true;
  }
  msg::AgentStatus st;
  st.vehicle_id(a.id);
  st.sim_time(sim_time_.load());
  st.overruns(a.overruns);
  st.failsafe_hold(true);
  st.samples_rejected(mission_listener_->rejected());
  st.state_age(static_cast<double>(now_ns - last_state.wall_stamp_ns()) * 1e-9);
  status_writer_->write(st);
}

void AgentNode::run_lockstep_step(const std::atomic<bool>& stop) {
  {
    std::unique_lock<std::mutex> lock(state_mutex_);
    state_cv_.wait_for(lock, kLockstepStopPoll, [&] { return state_serial_ != handled_serial_ || stop.load(); });
    if (state_serial_ == handled_serial_) return;
  }
  std::lock_guard<std::mutex> cycle(cycle_mutex_);
  std::uint64_t serial;
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    if (state_serial_ == handled_serial_) return;  // the DDS thread answered it meanwhile
    serial = state_serial_;
    // run() also calls this until the first view arrives, and that view may
    // come from a realtime simulator. Answering it here would wait up to
    // mission_wait_s (5 s) for the mission and then command from a view that
    // old: measured, an agent whose mission came 4.6 s late left its vehicle
    // uncommanded that long and then sent a command 4.59 s stale. The realtime
    // loop takes it from here (it never waits for the mission).
    if (!lockstep_) return;
  }
  if (take_frame()) lockstep_cycle(true);
  std::lock_guard<std::mutex> lock(state_mutex_);
  handled_serial_ = std::max(handled_serial_, serial);
}

bool AgentNode::take_frame() {
  std::lock_guard<std::mutex> lock(state_mutex_);
  std::uint64_t tick;
  if (!frame_complete_locked(tick)) return false;
  for (auto& a : agents_) a.cycle_view = a.latest_view;
  return true;
}

bool AgentNode::lockstep_cycle(bool may_wait) {
  const msg::VehicleView& s = agents_.front().cycle_view;  // the frame's header: one tick, one simulator
  const MissionRevisions wanted{s.formation_revision(), s.goal_revision(), s.obstacles_revision()};
  if (!mission_listener_->revisions().covers(wanted)) {
    if (!may_wait) return false;
    if (!mission_listener_->wait_for(wanted, options_.mission_wait_s))
      spdlog::warn("tick {}: mission revisions {}/{}/{} not received in {} s; using what we have", s.tick(),
                   wanted.formation, wanted.goal, wanted.obstacles, options_.mission_wait_s);
  }
  if (s.world_epoch() != epoch_) {
    if (epoch_ != 0) spdlog::warn("simulator restarted (new world epoch): following the new run");
    else spdlog::info("first view from the simulator (tick {}): flying", s.tick());
    epoch_ = s.world_epoch();
    handled_any_ = false;
  }
  const std::int64_t now = dds::wall_clock_ns();
  if (handled_any_ && s.tick() == handled_tick_) {
    // Retransmitted tick: our answer may have been lost; send it again.
    for (auto& a : agents_) a.command_pending = a.has_command && a.last_command.state_tick() == s.tick();
    send_pending();
    return true;
  }
  if (handled_any_ && s.tick() < handled_tick_) return true;  // stale sample
  refresh_mission();
  for (auto& a : agents_) cycle(a, now);
  send_pending();
  handled_tick_ = s.tick();
  handled_any_ = true;
  sim_time_ = s.sim_time();
  return true;
}

void AgentNode::run_realtime_cycle(std::int64_t now_ns) {
  std::lock_guard<std::mutex> cycle_lock(cycle_mutex_);
  realtime_cycle(now_ns);
}

void AgentNode::realtime_cycle(std::int64_t now_ns) {
  last_cycle_steady_ns_.store(steady_ns());
  refresh_mission();
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    for (auto& a : agents_) {
      a.cycle_view_valid = a.has_view;
      if (a.has_view) a.cycle_view = a.latest_view;
    }
  }
  bool any = false;
  for (auto& a : agents_) {
    if (!a.cycle_view_valid) continue;
    const msg::VehicleView& s = a.cycle_view;
    if (static_cast<double>(now_ns - s.wall_stamp_ns()) * 1e-9 > input_timeout_s_) {
      publish_hold_status(a, s, now_ns);
      continue;
    }
    if (s.world_epoch() != epoch_) {
      if (epoch_ != 0) spdlog::warn("simulator restarted (new world epoch)");
      else spdlog::info("first view from the simulator (t={:.2f}): flying", s.sim_time());
      epoch_ = s.world_epoch();
    }
    sim_time_ = std::max(sim_time_.load(), s.sim_time());
    cycle(a, now_ns);
    any = true;
  }
  if (any) send_pending();
}

int AgentNode::run(const std::atomic<bool>& stop) {
  std::string ids;
  for (const auto& a : agents_) ids += (ids.empty() ? "" : ",") + std::to_string(a.id);
  spdlog::info("agent(s) {} of scenario '{}': {} Hz, input timeout {} s", ids, scenario_.name, rate_hz_, input_timeout_s_);
  using Clock = std::chrono::steady_clock;
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / rate_hz_));
  auto deadline = Clock::now() + period;
  while (!stop.load()) {
    if (options_.duration_s > 0 && sim_time_ >= options_.duration_s) break;
    bool lockstep, have_state;
    {
      std::lock_guard<std::mutex> lock(state_mutex_);
      have_state = has_state_;
      lockstep = has_state_ && lockstep_;
    }
    if (lockstep || !have_state) {
      run_lockstep_step(stop);  // also waits for the first view
      deadline = Clock::now() + period;
      continue;
    }
    // Realtime: absolute deadlines, so the loop does not drift; a missed
    // deadline counts an overrun and the schedule skips ahead rather than bursting.
    // clock_nanosleep(TIMER_ABSTIME): a preemption before the call does not
    // move the wake-up, as it would with sleep_until's relative nanosleep.
    process::sleep_until(deadline);
    const auto now = Clock::now();
    if (now - deadline > period) {
      const auto missed = (now - deadline) / period;
      std::lock_guard<std::mutex> cycle(cycle_mutex_);  // the DDS thread's cycles read the counts
      for (auto& a : agents_) a.overruns += static_cast<std::uint64_t>(missed);
      deadline += missed * period;
    }
    deadline += period;
    if (options_.sync_to_state) {
      // Watchdog: the views drive the cycles; run one here only when none
      // ran for 1.5 periods (late or missing views: counted as overrun).
      const double since_last = static_cast<double>(steady_ns() - last_cycle_steady_ns_.load()) * 1e-9;
      if (since_last < 1.5 / rate_hz_) continue;
      std::lock_guard<std::mutex> cycle(cycle_mutex_);
      for (auto& a : agents_) ++a.overruns;
    }
    run_realtime_cycle(dds::wall_clock_ns());
  }
  std::uint64_t overruns = 0;
  {
    std::lock_guard<std::mutex> cycle(cycle_mutex_);
    for (const auto& a : agents_) overruns += a.overruns;
  }
  spdlog::info("stopping at t={:.2f} s; {} overruns, {} mission samples rejected", sim_time_.load(), overruns,
               mission_listener_->rejected());
  return 0;
}

}  // namespace swarm
