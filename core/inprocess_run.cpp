#include "core/inprocess_run.hpp"

#include <algorithm>
#include <cmath>

#include "core/mission_keeper.hpp"

namespace swarm {
namespace {

// One run's state and its per-tick steps, in the order sim_world and the
// agents take them in lockstep.
class InProcessRun {
 public:
  InProcessRun(const Scenario& sc, const InProcessOptions& opt)
      : sc_(sc),
        opt_(opt),
        ids_(sc.vehicle_ids()),
        keeper_(sc),
        world_(initial_world(sc, keeper_.mission())),
        snapshot_(world_.vehicles.size()),
        faulted_(opt.state_faults || opt.command_faults),
        faults_(opt.state_faults.value_or(LinkFaultSpec{}), opt.command_faults.value_or(LinkFaultSpec{}), ids_,
                sc.world.tick_period()),
        scenario_law_(opt.law ? nullptr : make_law(sc.controller)),
        law_(opt.law ? *opt.law : *scenario_law_) {
    rebuild_local();
    static_cast<RunStatistics&>(result_) = RunStatistics(sc.run.settle_tolerance, sc.run.settle_hold_s);
  }

  RunResult run() {
    const double duration = opt_.duration_s >= 0 ? opt_.duration_s : sc_.run.duration_s;
    const auto total_ticks = static_cast<std::uint64_t>(std::llround(duration * sc_.world.state_rate_hz));
    for (std::uint64_t tick = 0; tick <= total_ticks; ++tick) {
      // The mission at this tick's time, applied before the agents look.
      const KeeperUpdate kept = keeper_.update(world_);
      result_.mission_notes.insert(result_.mission_notes.end(), kept.notes.begin(), kept.notes.end());
      if (kept.changed) rebuild_local();
      take_snapshot();
      const FormationMetrics metrics = measure();
      const bool settled = result_.update(world_.time, metrics);
      result_.ticks = tick;
      RunSample sample;
      const bool record = opt_.record_every_ticks > 0 && tick % static_cast<std::uint64_t>(opt_.record_every_ticks) == 0;
      if (faulted_) command_through_faults(tick, record ? &sample : nullptr);
      else command_directly(record ? &sample : nullptr);
      if (record) {
        sample.time = world_.time;
        sample.vehicles = snapshot_;
        sample.metrics = metrics;
        result_.samples.push_back(std::move(sample));
      }
      if ((settled && opt_.stop_when_settled && sc_.timeline_done_at(world_.time)) || tick == total_ticks) break;
      auto events = advance_tick(world_, sc_.world);
      result_.events.insert(result_.events.end(), events.begin(), events.end());
    }
    result_.link_faults = faults_.counters();
    result_.final_mission = keeper_.mission();
    for (const auto& v : world_.vehicles) result_.final_vehicles.push_back({v.id, v.state, v.mode});
    return std::move(result_);
  }

 private:
  void rebuild_local() {
    const Mission& mission = keeper_.mission();
    local_.clear();
    for (VehicleId id : ids_)
      local_[id] = local_formation(mission.formation, id, sc_.controller.gain_normalisation, sc_.controller.bending);
  }

  // What the simulator publishes at this tick: the measured states.
  void take_snapshot() {
    for (std::size_t i = 0; i < world_.vehicles.size(); ++i) {
      const SimVehicle& v = world_.vehicles[i];
      snapshot_[i] = {v.id, measured_state(world_, v, sc_.world), v.mode};
    }
  }

  // The tick's metrics from the true positions, before the agents act.
  FormationMetrics measure() const {
    const Mission& mission = keeper_.mission();
    std::map<VehicleId, Eigen::Vector3d> positions;
    for (const auto& v : world_.vehicles) positions[v.id] = v.state.position;
    const FormationMetrics metrics = compute_metrics(positions, mission.formation, mission.goal, mission.obstacles);
    if (opt_.on_tick) opt_.on_tick(world_.time, metrics);
    return metrics;
  }

  // Every agent acts on this tick's states; its command applies at once.
  void command_directly(RunSample* sample) {
    const Mission& mission = keeper_.mission();
    const SwarmNeighbourhood neighbourhood(snapshot_, sc_.controller);  // one grid for every agent of this state
    for (VehicleId id : ids_) {
      const AgentCycleResult r = law_.compute({id, snapshot_, local_[id], mission.goal, mission.obstacles, &neighbourhood});
      apply_command(world_, id, r.command);
      if (sample) sample->commands[id] = r.command;
    }
  }

  // What sim_world and the agents do in lockstep with simulated-time faults:
  // each agent acts on the states its view holds, its command applies when
  // its link delivers it.
  void command_through_faults(std::uint64_t tick, RunSample* sample) {
    const Mission& mission = keeper_.mission();
    history_.add(tick, snapshot_);
    std::uint64_t oldest_view = tick;
    for (VehicleId id : ids_) {
      const StateView view = faults_.publish_state(id, tick);
      // A view only moves forward; without one yet, any tick in flight may come.
      oldest_view = view.has_state ? std::min(oldest_view, view.tick) : 0;
      const auto* held = faulted_view_states(view, tick, sc_.world.tick_period(), sc_.agent.input_timeout_s, history_);
      if (!held) {
        faults_.not_commanding(id);
        continue;
      }
      const AgentCycleResult r = law_.compute({id, *held, local_[id], mission.goal, mission.obstacles});
      if (!r.self_found) continue;
      faults_.send_command(id, tick, view.fresh ? view.phase : 0.0, r.command);
      if (sample) sample->commands[id] = r.command;
    }
    for (VehicleId id : ids_)
      if (const auto c = faults_.command_due(id, tick)) apply_command(world_, id, *c);
    history_.forget_before(oldest_view);
  }

  const Scenario& sc_;
  const InProcessOptions& opt_;
  const std::vector<VehicleId> ids_;
  MissionKeeper keeper_;
  WorldState world_;
  std::map<VehicleId, LocalFormation> local_;
  std::vector<VehicleSnapshot> snapshot_;
  const bool faulted_;
  SimulatedTimeFaults faults_;
  StateHistory<std::vector<VehicleSnapshot>> history_;
  const std::unique_ptr<const ControlLaw> scenario_law_;  // when opt.law is null: the scenario's controller.law
  const ControlLaw& law_;
  RunResult result_;
};

}  // namespace

RunResult run_in_process(const Scenario& scenario, const InProcessOptions& options) {
  return InProcessRun(scenario, options).run();
}

}  // namespace swarm
