// Micro benchmarks of the pure libraries (Google Benchmark), plus the
// in-process whole-swarm speed that the DDS lockstep speed is compared with.
//
//   build/bench/micro_bench --benchmark_format=json > micro.json
//
// Scenario files are read from SWARM_SCENARIO_DIR (default: the source tree's
// deploy/scenarios). Timings on a shared machine are noisy: bench/run_all.sh
// repeats and reports medians; nothing here asserts a time.
#include <benchmark/benchmark.h>

#include <condition_variable>
#include <cstdlib>
#include <map>
#include <mutex>
#include <thread>
#include <string>
#include <vector>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "core/agent_cycle.hpp"
#include "core/formation_controller.hpp"
#include "core/formation_shapes.hpp"
#include "core/inprocess_run.hpp"
#include "core/nested_saturation.hpp"
#include "core/potential_field.hpp"
#include "core/quadrotor_dynamics.hpp"
#include "core/scenario.hpp"
#include "core/world.hpp"
#include "dds/translators.hpp"
#include "swarm_msgs/swarmPubSubTypes.h"

#ifndef SWARM_SOURCE_DIR
#define SWARM_SOURCE_DIR "."
#endif

namespace {

using namespace swarm;

std::string scenario_path(const std::string& name) {
  const char* dir = std::getenv("SWARM_SCENARIO_DIR");
  return std::string(dir ? dir : SWARM_SOURCE_DIR "/deploy/scenarios") + "/" + name + ".yaml";
}

// A vehicle at the centre of a square lattice of `count` points of spacing
// 2 m, each point perturbed a little so no force is exactly zero.
struct SwarmFixture {
  std::vector<VehicleId> ids;
  std::vector<Vec2> points;
  Formation formation;
  std::vector<VehicleSnapshot> snapshots;

  SwarmFixture(std::size_t count, ShapeOptions::Density density) {
    for (std::size_t i = 0; i < count; ++i) ids.push_back(static_cast<VehicleId>(i + 1));
    points = shape_points("grid", count, 2.0);
    ShapeOptions options;
    options.density = density;
    formation = make_shape("grid", ids, ids.front(), options);
    snapshots.resize(count);
    for (std::size_t i = 0; i < count; ++i) {
      snapshots[i].id = ids[i];
      snapshots[i].mode = VehicleMode::kActive;
      snapshots[i].state.position = {points[i].x() + 0.05 * std::sin(1.0 + static_cast<double>(i)),
                                     points[i].y() + 0.05 * std::cos(2.0 + static_cast<double>(i)), 1.0};
      snapshots[i].state.velocity = {0.1, -0.05, 0.0};
    }
  }
  // The member with the most constrained neighbours (an interior vehicle).
  VehicleId busiest() const {
    std::map<VehicleId, int> degree;
    for (const auto& e : formation.edges) {
      ++degree[e.id_i];
      ++degree[e.id_j];
    }
    VehicleId best = ids.front();
    for (const auto& [id, d] : degree)
      if (d > degree[best]) best = id;
    return best;
  }
};

// --- potential field: eq. (26) for one vehicle with N neighbours -------------

void force_with_neighbours(benchmark::State& state, ShapeOptions::Density density) {
  const auto neighbours_count = static_cast<std::size_t>(state.range(0));
  const SwarmFixture swarm(neighbours_count + 1, density);
  const VehicleId self = swarm.busiest();
  const LocalFormation local = local_formation(swarm.formation, self);
  std::vector<Neighbour> neighbours;
  Vec2 self_position = Vec2::Zero();
  for (const auto& s : swarm.snapshots) {
    if (s.id == self) self_position = s.state.position.head<2>();
    else neighbours.push_back({s.id, s.state.position.head<2>(), true});
  }
  const std::optional<Vec2> goal = Vec2(5.0, 3.0);
  const std::vector<Obstacle> obstacles;
  const ObstacleGains obstacle_gains;
  for (auto _ : state) {
    ForceBreakdown f = total_force(self_position, neighbours, local, goal, obstacles, obstacle_gains);
    benchmark::DoNotOptimize(f);
  }
  state.counters["neighbours"] = static_cast<double>(neighbours.size());
  state.counters["constrained"] = static_cast<double>(local.constrained.size());
}

// Sparse grid: the vehicle is bound to its lattice neighbours and braces (<= 8
// edges), every other neighbour is only avoided: the scale scenarios' case.
void BM_ForceSparse(benchmark::State& state) { force_with_neighbours(state, ShapeOptions::Density::kSparse); }
// Dense: every pair constrained (the paper's matrix style).
void BM_ForceDense(benchmark::State& state) { force_with_neighbours(state, ShapeOptions::Density::kDense); }
BENCHMARK(BM_ForceSparse)->Arg(2)->Arg(10)->Arg(100);
BENCHMARK(BM_ForceDense)->Arg(2)->Arg(10)->Arg(100);

void BM_PairForce(benchmark::State& state) {
  const Vec2 a(0.3, -0.2), b(2.1, 0.4);
  const PairGains gains;
  for (auto _ : state) {
    Vec2 f = pair_force(a, b, 2.0, gains);
    benchmark::DoNotOptimize(f);
  }
}
BENCHMARK(BM_PairForce);

// --- nested saturation: eq. (37) once, and the whole position controller -------

void BM_NestedSaturationStep(benchmark::State& state) {
  const NestedSaturationParams params;
  const IntegratorChain chain{-1.0, 9.81, 1.0};
  ChainState x{0.7, 0.2, -0.05, 0.01};
  for (auto _ : state) {
    benchmark::DoNotOptimize(x);
    double u = nested_saturation(x, chain, params);
    benchmark::DoNotOptimize(u);
  }
}
BENCHMARK(BM_NestedSaturationStep);

// Eqs. (27), (28), (49), (57): pitch + roll nested saturation, altitude and yaw PD.
void BM_PositionControl(benchmark::State& state) {
  ControllerConfig config;
  QuadState s;
  s.position = {0.5, -0.3, 0.9};
  s.velocity = {0.2, 0.1, 0.05};
  s.euler = {0.02, -0.03, 0.1};
  const Vec2 force(0.8, -0.4);
  for (auto _ : state) {
    benchmark::DoNotOptimize(s);
    QuadInput in = position_control(s, force, config);
    benchmark::DoNotOptimize(in);
  }
}
BENCHMARK(BM_PositionControl);

// --- dynamics: one RK4 step of eqs. (2)-(7) --------------------------------------

void BM_Rk4Step(benchmark::State& state) {
  const VehicleParams params;
  QuadState s;
  s.position = {0, 0, 1};
  const QuadInput input{9.81, 0.01, -0.01, 0.0};
  for (auto _ : state) {
    s = rk4_step(s, input, params, 0.001);
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_Rk4Step);

// --- one agent's full control cycle, and every agent's ---------------------------

// N agents' full control step: agent_cycle (neighbour list, eq. 26, controller)
// for every vehicle of an N-vehicle sparse grid, as the agents of one tick do.
void BM_SwarmControlStep(benchmark::State& state) {
  const auto count = static_cast<std::size_t>(state.range(0));
  const SwarmFixture swarm(count, ShapeOptions::Density::kSparse);
  std::vector<LocalFormation> locals;
  for (VehicleId id : swarm.ids) locals.push_back(local_formation(swarm.formation, id));
  const std::optional<Vec2> goal = Vec2(5.0, 3.0);
  const std::vector<Obstacle> obstacles;
  const ControllerConfig config;
  for (auto _ : state) {
    for (std::size_t i = 0; i < count; ++i) {
      AgentCycleResult r = agent_cycle(swarm.ids[i], swarm.snapshots, locals[i], goal, obstacles, config);
      benchmark::DoNotOptimize(r);
    }
  }
  state.counters["agents"] = static_cast<double>(count);
  state.counters["seconds_per_agent"] =
      benchmark::Counter(static_cast<double>(count), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_SwarmControlStep)->Arg(3)->Arg(10)->Arg(30)->Arg(100)->Unit(benchmark::kMicrosecond);

// --- the simulator's tick: physics_rate/state_rate RK4 steps per vehicle, failsafe, collisions

void BM_WorldTick(benchmark::State& state) {
  const auto count = static_cast<std::size_t>(state.range(0));
  const SwarmFixture swarm(count, ShapeOptions::Density::kSparse);
  std::vector<std::pair<VehicleId, QuadState>> initial;
  for (const auto& s : swarm.snapshots) initial.emplace_back(s.id, s.state);
  WorldConfig config;  // 1000 Hz physics, 100 Hz ticks: 10 RK4 steps per vehicle
  config.command_timeout_s = 1e9;
  WorldState world = make_world(initial, config);
  for (VehicleId id : swarm.ids) apply_command(world, id, QuadInput{9.81, 0.0, 0.0, 0.0});
  for (auto _ : state) {
    auto events = advance_tick(world, config);
    benchmark::DoNotOptimize(events);
  }
  state.counters["vehicles"] = static_cast<double>(count);
}
BENCHMARK(BM_WorldTick)->Arg(3)->Arg(10)->Arg(30)->Arg(100)->Unit(benchmark::kMicrosecond);

// --- the batched state message: translation and CDR serialisation ------------------

msg::SwarmState swarm_state_message(std::size_t count) {
  const SwarmFixture swarm(count, ShapeOptions::Density::kSparse);
  msg::SwarmState m;
  m.tick(1234);
  m.sim_time(12.34);
  m.vehicles().resize(count);
  for (std::size_t i = 0; i < count; ++i)
    m.vehicles()[i] = dds::to_msg(swarm.snapshots[i].id, swarm.snapshots[i].state, swarm.snapshots[i].mode);
  return m;
}

// What an agent process does with each SwarmState before its agents run.
void BM_SnapshotsFromMessage(benchmark::State& state) {
  const msg::SwarmState m = swarm_state_message(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) {
    auto v = dds::snapshots_from_msg(m);
    benchmark::DoNotOptimize(v);
  }
}
BENCHMARK(BM_SnapshotsFromMessage)->Arg(3)->Arg(30)->Arg(100);

// CDR serialise + deserialise of one SwarmState (what the UDP / shared-memory
// transports pay per reader; data sharing skips the copy into the payload).
void BM_SwarmStateCdrRoundTrip(benchmark::State& state) {
  msg::SwarmState m = swarm_state_message(static_cast<std::size_t>(state.range(0)));
  msg::SwarmStatePubSubType type;
  const std::uint32_t size = type.getSerializedSizeProvider(&m)();
  eprosima::fastrtps::rtps::SerializedPayload_t payload(size);
  msg::SwarmState out;
  for (auto _ : state) {
    payload.length = 0;
    payload.pos = 0;
    type.serialize(&m, &payload);
    type.deserialize(&payload, &out);
    benchmark::DoNotOptimize(out);
  }
  state.counters["bytes"] = static_cast<double>(size);
}
BENCHMARK(BM_SwarmStateCdrRoundTrip)->Arg(3)->Arg(30)->Arg(100);

// --- what one thread hand-off costs on this machine ------------------------------

// Round trip between two threads through a mutex + condition variable: two
// wake-ups, the pattern every DDS listener -> loop thread hand-off in the
// processes pays (sim_world's command listeners -> its tick loop, an agent's
// state listener -> its cycle loop). The lockstep tick is a chain of such
// hand-offs, so this bounds its speed from below.
void BM_ThreadHandoffRoundTrip(benchmark::State& state) {
  std::mutex mutex;
  std::condition_variable cv;
  std::uint64_t ping = 0, pong = 0;
  bool stop = false;
  std::thread echo([&] {
    std::unique_lock<std::mutex> lock(mutex);
    while (true) {
      cv.wait(lock, [&] { return stop || ping != pong; });
      if (stop) return;
      pong = ping;
      cv.notify_all();
    }
  });
  for (auto _ : state) {
    std::unique_lock<std::mutex> lock(mutex);
    ++ping;
    cv.notify_all();
    cv.wait(lock, [&] { return pong == ping; });
  }
  {
    std::lock_guard<std::mutex> lock(mutex);
    stop = true;
  }
  cv.notify_all();
  echo.join();
}
BENCHMARK(BM_ThreadHandoffRoundTrip)->UseRealTime()->Unit(benchmark::kMicrosecond);

// --- the whole swarm in one process: the reference speed for the DDS lockstep run -

// Counter sim_s_per_wall_s: simulated seconds per wall second (no DDS, one
// thread). The lockstep DDS run's speed_factor divided by this is the cost of
// the processes and the network.
void BM_InProcessRun(benchmark::State& state, const std::string& name, double sim_seconds) {
  Scenario scenario;
  try {
    scenario = load_scenario(scenario_path(name));
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  InProcessOptions options;
  options.duration_s = sim_seconds;
  options.record_every_ticks = 0;
  double simulated = 0;
  for (auto _ : state) {
    RunResult r = run_in_process(scenario, options);
    simulated += static_cast<double>(r.ticks) * scenario.world.tick_period();
    benchmark::DoNotOptimize(r);
  }
  state.counters["vehicles"] = static_cast<double>(scenario.vehicles.size());
  state.counters["sim_s_per_wall_s"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
  // Simulated seconds per iteration: with cpu_time this gives sim s per CPU s,
  // which other work on a shared machine disturbs far less than wall time.
  state.counters["sim_s_per_iteration"] =
      benchmark::Counter(simulated / static_cast<double>(state.iterations()), benchmark::Counter::kAvgThreads);
}
BENCHMARK_CAPTURE(BM_InProcessRun, paper_delta, std::string("paper_delta"), 20.0)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_InProcessRun, grid_10, std::string("grid_10"), 20.0)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_InProcessRun, grid_30, std::string("grid_30"), 10.0)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_InProcessRun, grid_100, std::string("grid_100"), 5.0)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);

}  // namespace

BENCHMARK_MAIN();
