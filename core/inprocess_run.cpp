#include "core/inprocess_run.hpp"

#include <algorithm>
#include <cmath>

#include "core/agent_views.hpp"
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
        // The network (neighbours' states) acts in the views; this, the actuation path, on the commands.
        faults_(LinkFaultSpec{}, opt.command_faults.value_or(LinkFaultSpec{}), ids_, sc.world.tick_period()),
        scenario_law_(opt.law ? nullptr : make_law(sc.controller)),
        law_(opt.law ? *opt.law : *scenario_law_),
        views_(law_, sc.controller, opt.state_faults.value_or(LinkFaultSpec{}), sc.world.tick_period(),
               sc.agent.input_timeout_s) {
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
      act(tick, record ? &sample : nullptr);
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
    result_.link_faults.states_lost = views_.states_lost();
    result_.link_faults.neighbours_stale = views_.neighbours_stale();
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

  // What sim_world and the agents do in lockstep: each agent acts on its
  // view of this tick (own state onboard, the neighbours it needs as its
  // links delivered them). Without faults its command applies at once; with
  // them, when its command link delivers it.
  void act(std::uint64_t tick, RunSample* sample) {
    const Mission& mission = keeper_.mission();
    views_.add_tick(tick, snapshot_);
    for (VehicleId id : ids_) {
      const LocalFormation& formation = local_[id];
      views_.view_for(id, formation, view_);
      view_vehicles(view_, view_states_);
      const AgentCycleResult r = law_.compute({id, view_states_, formation, mission.goal, mission.obstacles});
      if (!faulted_) {
        apply_command(world_, id, r.command);
        if (sample) sample->commands[id] = r.command;
        continue;
      }
      if (!r.self_found) {
        faults_.not_commanding(id);
        continue;
      }
      faults_.send_command(id, tick, 0.0, r.command);  // own state is onboard: computed at the tick
      if (sample) sample->commands[id] = r.command;
    }
    if (!faulted_) return;
    for (VehicleId id : ids_)
      if (const auto c = faults_.command_due(id, tick)) apply_command(world_, id, *c);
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
  const std::unique_ptr<const ControlLaw> scenario_law_;  // when opt.law is null: the scenario's controller.law
  const ControlLaw& law_;
  ViewBuilder views_;
  VehicleView view_;                         // scratch, one agent's
  std::vector<VehicleSnapshot> view_states_;  // scratch: view_vehicles(view_)
  RunResult result_;
};

}  // namespace

RunResult run_in_process(const Scenario& scenario, const InProcessOptions& options) {
  return InProcessRun(scenario, options).run();
}

}  // namespace swarm
