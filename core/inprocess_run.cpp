#include "core/inprocess_run.hpp"

#include <algorithm>
#include <cmath>

namespace swarm {

RunResult run_in_process(const Scenario& sc, const InProcessOptions& opt) {
  std::vector<std::pair<VehicleId, QuadState>> initial;
  for (const auto& v : sc.vehicles) initial.emplace_back(v.id, v.initial);
  WorldState world = make_world(initial, sc.world);
  Mission mission = mission_from_scenario(sc);
  world.obstacles = mission.obstacles;
  const auto ids = sc.vehicle_ids();
  std::map<VehicleId, LocalFormation> local;
  auto rebuild_local = [&] {
    local.clear();
    for (VehicleId id : ids) local[id] = local_formation(mission.formation, id, sc.controller.gain_normalisation, sc.controller.bending);
  };
  rebuild_local();

  RunResult result;
  static_cast<RunStatistics&>(result) = RunStatistics(sc.run.settle_tolerance, sc.run.settle_hold_s);
  const double duration = opt.duration_s >= 0 ? opt.duration_s : sc.run.duration_s;
  const auto total_ticks = static_cast<std::uint64_t>(std::llround(duration * sc.world.state_rate_hz));
  std::size_t next_event = 0;
  std::vector<VehicleSnapshot> snapshot(world.vehicles.size());
  const bool faulted = opt.state_faults || opt.command_faults;
  SimulatedTimeFaults faults(opt.state_faults.value_or(LinkFaultSpec{}), opt.command_faults.value_or(LinkFaultSpec{}),
                             ids, sc.world.tick_period());
  StateHistory<std::vector<VehicleSnapshot>> history;

  RedealWatch redeal(sc.redeal);
  std::vector<std::pair<VehicleId, Vec2>> planar;
  for (std::uint64_t tick = 0; tick <= total_ticks; ++tick) {
    // Mission timeline at this tick's time (applied before the agents look),
    // then the keeper's re-deal of a stalled shape, as sim_world does them.
    planar.clear();
    for (const auto& v : world.vehicles) planar.emplace_back(v.id, v.state.position.head<2>());
    while (next_event < sc.timeline.size() && sc.timeline[next_event].time <= world.time + 1e-9) {
      if (apply_event(mission, sc.timeline[next_event], sc.world.limits, ids, planar).empty()) {
        world.obstacles = mission.obstacles;
        rebuild_local();
        redeal.restart(world.time);
      }
      ++next_event;
    }
    if (auto next = redeal.update(world.time, mission.formation, planar)) {
      mission.formation = std::move(*next);
      ++mission.revisions.formation;
      rebuild_local();
    }
    for (std::size_t i = 0; i < world.vehicles.size(); ++i) {
      const SimVehicle& v = world.vehicles[i];
      snapshot[i] = {v.id, measured_state(world, v, sc.world), v.mode};
    }
    std::map<VehicleId, Eigen::Vector3d> positions;
    for (const auto& v : world.vehicles) positions[v.id] = v.state.position;
    const FormationMetrics metrics = compute_metrics(positions, mission.formation, mission.goal, mission.obstacles);
    if (opt.on_tick) opt.on_tick(world.time, metrics);
    const bool settled = result.update(world.time, metrics);
    result.ticks = tick;

    RunSample sample;
    const bool record = opt.record_every_ticks > 0 && tick % static_cast<std::uint64_t>(opt.record_every_ticks) == 0;
    if (!faulted) {
      const SwarmNeighbourhood swarm(snapshot, sc.controller);
      for (VehicleId id : ids) {
        const AgentCycleResult r = agent_cycle(id, swarm, local[id], mission.goal, mission.obstacles, sc.controller);
        apply_command(world, id, r.command);
        if (record) sample.commands[id] = r.command;
      }
    } else {
      // What sim_world and the agents do in lockstep with simulated-time faults.
      history.add(tick, snapshot);
      std::uint64_t oldest_view = tick;
      for (VehicleId id : ids) {
        const StateView view = faults.publish_state(id, tick);
        const AgentInput input = classify_agent_input(view, tick, sc.world.tick_period(), sc.agent.input_timeout_s);
        const std::vector<VehicleSnapshot>* held = view.has_state ? history.find(view.tick) : nullptr;
        // A view only moves forward; without one yet, any tick in flight may come.
        oldest_view = view.has_state ? std::min(oldest_view, view.tick) : 0;
        if (input == AgentInput::kNone || input == AgentInput::kTimedOut || !held) {
          faults.not_commanding(id);
          continue;
        }
        const AgentCycleResult r = agent_cycle(id, *held, local[id], mission.goal, mission.obstacles, sc.controller);
        if (!r.self_found) continue;
        faults.send_command(id, tick, input == AgentInput::kFresh ? view.phase : 0.0, r.command);
        if (record) sample.commands[id] = r.command;
      }
      for (VehicleId id : ids)
        if (const auto c = faults.command_due(id, tick)) apply_command(world, id, *c);
      history.forget_before(oldest_view);
    }
    if (record) {
      sample.time = world.time;
      sample.vehicles = snapshot;
      sample.metrics = metrics;
      result.samples.push_back(std::move(sample));
    }
    if ((settled && opt.stop_when_settled && sc.timeline_done_at(world.time)) || tick == total_ticks) break;
    auto events = advance_tick(world, sc.world);
    result.events.insert(result.events.end(), events.begin(), events.end());
  }
  result.link_faults = faults.counters();
  result.final_mission = mission;
  for (const auto& v : world.vehicles) result.final_vehicles.push_back({v.id, v.state, v.mode});
  return result;
}

}  // namespace swarm
