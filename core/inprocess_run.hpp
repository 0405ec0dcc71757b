#pragma once
// The whole swarm flown in one process through the same libraries the DDS
// processes use (agent_cycle, world, mission): the reference the multi-process
// lockstep run must reproduce, and a fast batch runner.
#include <functional>
#include <map>
#include <optional>
#include <vector>

#include "core/agent_cycle.hpp"
#include "core/control_law.hpp"
#include "core/formation_metrics.hpp"
#include "core/link_faults.hpp"
#include "core/mission.hpp"
#include "core/mission_keeper.hpp"
#include "core/scenario.hpp"
#include "core/world.hpp"

namespace swarm {

struct InProcessOptions {
  double duration_s = -1;          // < 0: the scenario's run.duration_s
  bool stop_when_settled = false;  // end once settled, after the scenario's last timeline event
  int record_every_ticks = 1;      // keep every n-th tick's sample (0: none)
  // Latency and loss in simulated time (core/link_faults.hpp), as sim_world's
  // --state-faults / --command-faults apply them in lockstep. state_faults is
  // the network: it acts per link j -> i on the neighbours in each agent's
  // view (core/agent_views.hpp), never on its own state. command_faults is
  // the actuation path, agent -> vehicle, per vehicle. Either given (even
  // fault-free) routes the commands through the model.
  std::optional<LinkFaultSpec> state_faults;
  std::optional<LinkFaultSpec> command_faults;
  // Called at every tick with that tick's time and metrics (before the
  // agents act), e.g. to judge a run without keeping its samples.
  std::function<void(double time, const FormationMetrics& metrics)> on_tick;
  // The law every agent flies (core/control_law.hpp); null: the one the
  // scenario's controller.law names. Not owned: must outlive the run.
  const ControlLaw* law = nullptr;
};

struct RunSample {
  double time = 0;  // sim s
  std::vector<VehicleSnapshot> vehicles;
  std::map<VehicleId, QuadInput> commands;  // command computed at this tick (none: not commanding)
  FormationMetrics metrics;
};

// The run's statistics (core/formation_metrics.hpp: settle times, settled,
// minima, final metrics; the same type and meaning as the recorder's
// summary.json), plus what only the in-process runner has.
struct RunResult : RunStatistics {
  std::vector<RunSample> samples;
  std::vector<WorldEvent> events;
  std::uint64_t ticks = 0;
  Mission final_mission;
  std::vector<VehicleSnapshot> final_vehicles;  // true states at the last tick
  LinkFaultCounters link_faults;    // with state_faults / command_faults
  std::vector<MissionNote> mission_notes;  // the keeper's timeline events applied or refused, re-deals
};

RunResult run_in_process(const Scenario& scenario, const InProcessOptions& options = {});

}  // namespace swarm
