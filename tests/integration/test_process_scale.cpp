// One agent process per vehicle at swarm size (label scale, DDS domains 91
// and 94): grid_100 with 100 agent processes in lockstep and grid_30 with 30
// in realtime. Every agent must be matched before the start timeout (the
// simulator says "all N agents matched"), and every tick must be answered by
// every agent (lockstep) / every vehicle commanded throughout (realtime).
#include <gtest/gtest.h>

#include <chrono>
#include <iostream>

#include "process_harness.hpp"

namespace swarm::test {
namespace {

struct ScaleRun {
  nlohmann::json stats;
  double matched_after_s = -1;  // wall seconds from the first process to "all N agents matched"
  double total_s = 0;           // wall seconds from the first process to sim_world's exit
};

ScaleRun fly(const std::string& dir, int domain, const std::string& scenario_name, int vehicles,
             const std::vector<std::string>& clock) {
  Swarm swarm(dir, domain, scenario(scenario_name));
  const auto t0 = std::chrono::steady_clock::now();
  auto since = [&t0] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  std::vector<std::string> sim_args = clock;
  for (const std::string a : {"--duration", "5", "--start-timeout", "120", "--stats"}) sim_args.push_back(a);
  sim_args.push_back(dir + "/sim_stats.json");
  swarm.start_sim(sim_args);
  for (int id = 1; id <= vehicles; ++id) swarm.start_agent(id);
  ScaleRun run;
  const std::string matched = "all " + std::to_string(vehicles) + " agents matched";
  if (wait_for_text(dir + "/sim_world.log", matched, 150.0)) run.matched_after_s = since();
  EXPECT_EQ(swarm.sim->wait(240.0), 0) << read_text(dir + "/sim_world.log");
  run.total_s = since();
  const std::string log = read_text(dir + "/sim_world.log");
  EXPECT_NE(log.find(matched), std::string::npos) << log;
  EXPECT_EQ(log.find("start timeout"), std::string::npos) << log;
  run.stats = read_json(dir + "/sim_stats.json");
  return run;
}

TEST(ProcessScale, HundredAgentProcessesMatchAndFlyLockstep) {
  const std::string dir = scratch_dir("scale_grid_100_lockstep");
  const ScaleRun run = fly(dir, 91, "grid_100.yaml", 100, {"--clock", "lockstep"});
  const auto& received = run.stats["commands_received"];
  ASSERT_EQ(received.size(), 100u) << run.stats.dump();
  const auto ticks = run.stats["states_published"].get<long>();
  EXPECT_GE(ticks, 500);
  // Lockstep: tick k advances on every live agent's command for tick k.
  for (const auto& [vehicle, count] : received.items()) EXPECT_GE(count.get<long>(), 500) << "vehicle " << vehicle;
  EXPECT_EQ(run.stats["collisions"].get<long>(), 0);
  std::cout << "grid_100, 100 agent processes, lockstep: all matched after " << run.matched_after_s << " s, 5 s flown in "
            << run.stats["wall_time_s"].get<double>() << " s wall ("
            << run.stats["real_time_factor"].get<double>() << "x), " << run.total_s << " s in all\n";
}

TEST(ProcessScale, ThirtyAgentProcessesMatchAndFlyRealtime) {
  const std::string dir = scratch_dir("scale_grid_30_realtime");
  const ScaleRun run = fly(dir, 94, "grid_30.yaml", 30, {"--clock", "realtime"});
  const auto& received = run.stats["commands_received"];
  ASSERT_EQ(received.size(), 30u) << run.stats.dump();
  // What the processes did, not wall time: every agent answered at least
  // half of the states sim_world published (100 Hz; a CPU hog stalls some).
  const auto states = run.stats["states_published"].get<long>();
  for (const auto& [vehicle, count] : received.items()) EXPECT_GE(count.get<long>(), states / 2) << "vehicle " << vehicle;
  EXPECT_EQ(run.stats["collisions"].get<long>(), 0);
  std::cout << "grid_30, 30 agent processes, realtime: all matched after " << run.matched_after_s
            << " s, real-time factor " << run.stats["real_time_factor"] << ", sense-to-actuate "
            << run.stats["latency_ms"].dump() << "\n";
}

}  // namespace
}  // namespace swarm::test
