// Multi-process and closed-loop tiers: the real sim_world, agent and
// ground_station executables over Fast DDS, each test on its own domain id.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <map>
#include <sstream>

#include "core/inprocess_run.hpp"
#include "core/scenario.hpp"
#include "dds/participant.hpp"
#include "process_harness.hpp"
#include "swarm_msgs/swarmPubSubTypes.h"
#include "swarm_msgs/topics.hpp"

namespace swarm::test {
namespace {

void expect_delta_converged(const nlohmann::json& s, double tolerance) {
  ASSERT_EQ(s["pairs"].size(), 3u);
  for (const auto& p : s["pairs"]) {
    EXPECT_NEAR(p["distance_m"].get<double>(), 2.0, tolerance) << p.dump();
  }
  EXPECT_LT(s["goal_error_m"].get<double>(), tolerance);
  EXPECT_EQ(s["collisions"].get<int>(), 0);
}

// Issue: the paper's delta flown by the real processes in lockstep converges,
// and (lockstep is deterministic) ends exactly where the in-process run does.
TEST(SwarmProcesses, PaperDeltaLockstepConvergesAndMatchesInProcess) {
  const std::string dir = scratch_dir("paper_delta_lockstep");
  Swarm swarm(dir, 60, scenario("paper_delta.yaml"));
  swarm.start_sim({"--clock", "lockstep", "--min-state-readers", "4", "--duration", "200", "--stats", dir + "/sim_stats.json"});
  for (int id : {1, 2, 3}) swarm.start_agent(id);
  swarm.start_recorder(dir + "/run", {"--until-settled", "--duration", "150", "--quiet"});
  ASSERT_EQ(swarm.recorder->wait(120.0), 0) << read_text(dir + "/ground_station.log");
  const auto s = read_json(dir + "/run/summary.json");
  expect_delta_converged(s, 0.05);
  EXPECT_GT(s["min_pair_separation_m"].get<double>(), 0.5);
  // The recorder is a best-effort reader that the lockstep simulator does not
  // wait for: descheduled by a CPU hog it misses ticks (measured: 164 of
  // ~6600), and counts them; without load it misses none.
  EXPECT_LE(s["state_ticks_missed"].get<double>(), 0.1 * s["state_samples"].get<double>());
  // The DDS receive thread that takes a tick's last answer advances the
  // world and publishes the next state itself (no hand-off to the
  // tick thread); the tick thread steps only after a timeout or when nothing
  // is awaited. Bit-identical to the in-process run all the same (below).
  // (The recorder stopped at the settle; the simulator, still flying, stops
  // on Ctrl-C and writes its stats.)
  swarm.sim->signal(SIGINT);
  ASSERT_EQ(swarm.sim->wait(30.0), 0) << read_text(dir + "/sim_world.log");
  const auto stats = read_json(dir + "/sim_stats.json");
  EXPECT_GE(stats["ticks_advanced_by_listener"].get<double>(), 0.9 * stats["states_published"].get<double>()) << stats.dump();
  std::printf("[ measured ] %.0f of %.0f ticks advanced by a DDS receive thread\n",
              stats["ticks_advanced_by_listener"].get<double>(), stats["states_published"].get<double>());

  // The in-process reference, stopped by the same settle rule.
  const Scenario sc = load_scenario(scenario("paper_delta.yaml"));
  InProcessOptions opt;
  opt.stop_when_settled = true;
  opt.duration_s = 150;
  opt.record_every_ticks = 0;
  const RunResult ref = run_in_process(sc, opt);
  ASSERT_TRUE(ref.settled);
  EXPECT_NEAR(s["settled_at_s"].get<double>(), ref.settled_at, 1e-9);
  for (const auto& p : ref.final_metrics.pairs) {
    bool found = false;
    for (const auto& q : s["pairs"]) {
      if (q["i"].get<unsigned>() == p.id_i && q["j"].get<unsigned>() == p.id_j) {
        // summary.json prints 6 significant digits.
        EXPECT_NEAR(q["distance_m"].get<double>(), p.distance, 1e-5);
        found = true;
      }
    }
    EXPECT_TRUE(found);
  }
}

// Olfati-Saber's flocking (controller.law: flocking, docs/laws.md) through the
// real agents, paper_delta without its goal: the agent process flies the law
// through the same seam as the in-process runner, and lockstep ends where the
// in-process run does. (The three end as a bent chain, not the delta: 1 at d
// from 2 and from 3, 2 and 3 beyond r = 2.4 m, a local minimum of V that
// algorithm 2 without a goal keeps; the pairs are compared as they are.)
TEST(SwarmProcesses, FlockingLockstepMatchesInProcess) {
  const std::string dir = scratch_dir("flocking_lockstep");
  const std::string path = dir + "/paper_delta_flocking.yaml";
  std::string text = read_text(scenario("paper_delta.yaml"));
  const auto replace = [&](const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  };
  replace("\ngoal: {x: 3.0, y: 2.0}", "\ngoal: null");
  replace("\ncontroller:\n", "\ncontroller:\n  law: flocking\n");
  std::ofstream(path) << text;
  const Scenario sc = load_scenario(path);
  ASSERT_EQ(sc.controller.law, ControlLawKind::kFlocking);
  ASSERT_FALSE(sc.goal);

  Swarm swarm(dir, 58, path);
  swarm.start_sim({"--clock", "lockstep", "--min-state-readers", "4", "--duration", "200"});
  for (int id : {1, 2, 3}) swarm.start_agent(id);
  swarm.start_recorder(dir + "/run", {"--duration", "60", "--quiet"});
  ASSERT_EQ(swarm.recorder->wait(120.0), 0) << read_text(dir + "/ground_station.log");
  swarm.sim->signal(SIGINT);
  ASSERT_EQ(swarm.sim->wait(30.0), 0) << read_text(dir + "/sim_world.log");
  const auto s = read_json(dir + "/run/summary.json");
  EXPECT_EQ(s["collisions"].get<int>(), 0);

  InProcessOptions opt;
  opt.duration_s = 60;
  opt.record_every_ticks = 0;
  const RunResult ref = run_in_process(sc, opt);
  ASSERT_EQ(s["pairs"].size(), ref.final_metrics.pairs.size());
  int at_d = 0;
  for (const auto& p : ref.final_metrics.pairs) {
    at_d += std::abs(p.distance - 2.0) < 0.01;
    bool found = false;
    for (const auto& q : s["pairs"])
      if (q["i"].get<unsigned>() == p.id_i && q["j"].get<unsigned>() == p.id_j) {
        // summary.json prints 6 significant digits; the flock is at rest by 60 s.
        EXPECT_NEAR(q["distance_m"].get<double>(), p.distance, 1e-5) << q.dump();
        found = true;
      }
    EXPECT_TRUE(found);
  }
  EXPECT_GE(at_d, 2) << "the lattice pairs within r are at d";
}

// One RunStatistics for the recorder and the in-process runner.
// The delta settles (~66 s), a goal move at 80 s breaks it and it settles
// again: the recorder used to report the second settle time as settled_at
// where run_in_process reported the first. Now both report both, and the
// settle times, minima and verdict agree exactly (lockstep is deterministic
// and the record is complete: exit 0, no tick missed).
TEST(SwarmProcesses, RecorderAndInProcessRunReportTheSameStatistics) {
  const std::string dir = scratch_dir("run_statistics");
  const std::string path = dir + "/resettle.yaml";
  std::ofstream(path) << read_text(scenario("paper_delta.yaml")) << "\ntimeline:\n  - {at: 80, goal: {x: 5.0, y: 2.0}}\n";
  const Scenario sc = load_scenario(path);
  InProcessOptions opt;
  opt.duration_s = 140;
  opt.record_every_ticks = 0;
  const RunResult ref = run_in_process(sc, opt);
  ASSERT_EQ(ref.times_settled, 2u) << "the run must settle, break and settle again, or the test proves nothing";
  ASSERT_LT(ref.first_settled_at, 80.0);
  ASSERT_GT(ref.settled_at, 80.0);

  Swarm swarm(dir, 131, path);
  swarm.start_sim({"--clock", "lockstep", "--min-state-readers", "4", "--duration", "200"});
  for (int id : {1, 2, 3}) swarm.start_agent(id);
  swarm.start_recorder(dir + "/run", {"--duration", "140", "--quiet"});
  ASSERT_EQ(swarm.recorder->wait(200.0), 0) << read_text(dir + "/ground_station.log");
  const auto s = read_json(dir + "/run/summary.json");
  ASSERT_EQ(s["state_ticks_missed"].get<int>(), 0);
  EXPECT_EQ(s["settled"].get<bool>(), ref.settled);
  EXPECT_EQ(s["times_settled"].get<std::uint64_t>(), ref.times_settled);
  EXPECT_DOUBLE_EQ(s["first_settled_at_s"].get<double>(), ref.first_settled_at);
  EXPECT_DOUBLE_EQ(s["settled_at_s"].get<double>(), ref.settled_at);
  EXPECT_DOUBLE_EQ(s["settle_time_0.1_s"].get<double>(), ref.settle.settle_time(0));
  EXPECT_DOUBLE_EQ(s["settle_time_0.05_s"].get<double>(), ref.settle.settle_time(1));
  EXPECT_DOUBLE_EQ(s["min_pair_separation_m"].get<double>(), ref.min_separation);
  EXPECT_DOUBLE_EQ(s["max_pair_error_m"].get<double>(), ref.final_metrics.max_error);
  EXPECT_DOUBLE_EQ(s["goal_error_m"].get<double>(), ref.final_metrics.goal_error);
  EXPECT_EQ(s["state_samples"].get<std::uint64_t>(), ref.sample_count);
}

// Issue: the obstacle case: never inside the obstacle, formation reaches the goal.
TEST(SwarmProcesses, PaperObstacleLockstepAvoidsAndArrives) {
  const std::string dir = scratch_dir("paper_obstacle_lockstep");
  Swarm swarm(dir, 61, scenario("paper_obstacle.yaml"));
  swarm.start_sim({"--clock", "lockstep", "--min-state-readers", "4", "--duration", "250"});
  for (int id : {1, 2, 3}) swarm.start_agent(id);
  swarm.start_recorder(dir + "/run", {"--until-settled", "--duration", "200", "--quiet"});
  ASSERT_EQ(swarm.recorder->wait(150.0), 0) << read_text(dir + "/ground_station.log");
  const auto s = read_json(dir + "/run/summary.json");
  expect_delta_converged(s, 0.05);
  ASSERT_FALSE(s["min_obstacle_clearance_m"].is_null());
  EXPECT_GT(s["min_obstacle_clearance_m"].get<double>(), 0.0);
  // The obstacle really was in the way: someone came within its influence distance (2 m).
  EXPECT_LT(s["min_obstacle_clearance_m"].get<double>(), 1.0);
}

// Issue: realtime mode: states and commands flow at their configured rates.
TEST(SwarmProcesses, RealtimeRatesMatchConfiguration) {
  const std::string dir = scratch_dir("realtime_rates");
  Swarm swarm(dir, 62, scenario("paper_delta.yaml"));
  swarm.start_sim({"--clock", "realtime", "--min-state-readers", "4", "--duration", "5", "--stats", dir + "/sim_stats.json"});
  for (int id : {1, 2, 3}) swarm.start_agent(id);
  swarm.start_recorder(dir + "/run", {"--duration", "4.9", "--quiet"});
  ASSERT_EQ(swarm.sim->wait(60.0), 0) << read_text(dir + "/sim_world.log");
  ASSERT_EQ(swarm.recorder->wait(20.0), 0) << read_text(dir + "/ground_station.log");
  const auto stats = read_json(dir + "/sim_stats.json");
  const double wall = stats["wall_time_s"].get<double>();
  const double sim_time = stats["sim_time_s"].get<double>();
  EXPECT_NEAR(sim_time, 5.0, 1e-9);
  // Realtime pacing, apart from the time the schedule slipped when the
  // machine could not keep up (sim_world reports it).
  EXPECT_NEAR(sim_time / (wall - stats["slipped_s"].get<double>()), 1.0, 0.05) << "realtime pacing";
  // 100 Hz states: 5 s -> 501 samples (tick 0..500).
  EXPECT_EQ(stats["states_published"].get<int>(), 501);
  // 100 Hz agents over ~5 s of wall time: every period either sent a command
  // or was counted as an overrun by the agent itself (status.csv), so this
  // holds with a CPU hog too, where 100 Hz x wall time alone does not
  // (measured under load: 317 commands against a 450 bound).
  std::map<std::string, double> overruns;
  {
    std::ifstream status(dir + "/run/status.csv");
    std::string line;
    std::getline(status, line);  // t,id,...,overruns (11th),...
    while (std::getline(status, line)) {
      std::stringstream fields(line);
      std::vector<std::string> f;
      for (std::string x; std::getline(fields, x, ',');) f.push_back(x);
      if (f.size() >= 11) overruns[f[1]] = std::atof(f[10].c_str());
    }
  }
  double commands = 0;
  for (const auto& [id, count] : stats["commands_received"].items()) {
    commands += count.get<double>();
    EXPECT_GT(count.get<double>() + overruns[id], 0.8 * 100 * wall)
        << "vehicle " << id << ": " << count << " commands, " << overruns[id] << " overruns";
    EXPECT_LT(count.get<double>(), 1.1 * 100 * wall) << "vehicle " << id;  // never faster than configured
    EXPECT_LE(count.get<double>(), stats["states_published"].get<double>() * 1.05) << "one command per state at most";
  }
  const auto s = read_json(dir + "/run/summary.json");
  // The recorder is a best-effort reader: what it missed it counts.
  EXPECT_GE(s["state_samples"].get<int>() + s["state_ticks_missed"].get<int>(), 480);
  EXPECT_GT(s["state_samples"].get<int>(), 250);
  EXPECT_EQ(s["clock"].get<std::string>(), "realtime");
  EXPECT_GT(s["status_samples"].get<double>(), 0.7 * commands) << "one status per command";
}

// Issue: the launcher starts everything, logs each process, stops all, and
// returns the ground station's verdict.
TEST(SwarmProcesses, LauncherFliesPaperDelta) {
  const std::string dir = scratch_dir("launcher");
  Process launcher({"/bin/bash", source_dir() + "/deploy/run_swarm.sh", scenario("paper_delta.yaml"), "--until-settled",
                    "--domain", "63", "--run-dir", dir + "/run", "--build-dir", build_dir(), "--quiet"},
                   dir + "/launcher.log");
  ASSERT_EQ(launcher.wait(120.0), 0) << read_text(dir + "/launcher.log");
  for (const char* f : {"states.csv", "errors.csv", "status.csv", "events.csv", "mission.csv", "summary.json",
                        "sim_world.log", "agent_1.log", "agent_2.log", "agent_3.log", "ground_station.log", "sim_stats.json"})
    EXPECT_TRUE(std::filesystem::exists(dir + "/run/" + f)) << f;
  EXPECT_EQ(read_text(dir + "/run/states.csv").substr(0, 33), "t,id,x,y,z,vx,vy,vz,phi,theta,psi");
  EXPECT_EQ(read_text(dir + "/run/errors.csv").substr(0, 19), "t,e_1_2,e_1_3,e_2_3");
  expect_delta_converged(read_json(dir + "/run/summary.json"), 0.05);
}

// --agents-per-process auto takes the fastest lockstep layout (here
// the three agents in one process) and says so on the launcher's first line;
// in realtime it keeps one process per vehicle. A bad value is one line, exit 2.
TEST(SwarmProcesses, LauncherAutoLayoutBatchesLockstepAndSaysSo) {
  const std::string dir = scratch_dir("launcher_auto_layout");
  Process lockstep({"/bin/bash", source_dir() + "/deploy/run_swarm.sh", scenario("paper_delta.yaml"), "--duration", "10",
                    "--agents-per-process", "auto", "--domain", "97", "--run-dir", dir + "/lockstep", "--build-dir",
                    build_dir(), "--quiet"},
                   dir + "/lockstep.log");
  ASSERT_EQ(lockstep.wait(120.0), 0) << read_text(dir + "/lockstep.log");
  const std::string first = read_text(dir + "/lockstep.log").substr(0, read_text(dir + "/lockstep.log").find('\n'));
  EXPECT_NE(first.find("3 vehicles in 1 agent process(es) (auto layout for a lockstep batch: 3 agents per process"),
            std::string::npos) << first;
  EXPECT_TRUE(std::filesystem::exists(dir + "/lockstep/agent_1_2_3.log"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/lockstep/agent_1.log"));
  EXPECT_TRUE(read_json(dir + "/lockstep/summary.json")["complete"].get<bool>());

  Process realtime({"/bin/bash", source_dir() + "/deploy/run_swarm.sh", scenario("paper_delta.yaml"), "--clock", "realtime",
                    "--duration", "2", "--agents-per-process", "auto", "--domain", "97", "--run-dir", dir + "/realtime",
                    "--build-dir", build_dir(), "--quiet"},
                   dir + "/realtime.log");
  ASSERT_EQ(realtime.wait(120.0), 0) << read_text(dir + "/realtime.log");
  EXPECT_NE(read_text(dir + "/realtime.log").find("3 vehicles in 3 agent process(es) (auto layout: one agent per process (realtime))"),
            std::string::npos) << read_text(dir + "/realtime.log");
  for (const char* f : {"agent_1.log", "agent_2.log", "agent_3.log"}) EXPECT_TRUE(std::filesystem::exists(dir + "/realtime/" + f)) << f;

  Process bad({"/bin/bash", source_dir() + "/deploy/run_swarm.sh", scenario("paper_delta.yaml"), "--agents-per-process", "fast",
               "--build-dir", build_dir()},
              dir + "/bad.log");
  EXPECT_EQ(bad.wait(30.0), 2);
  EXPECT_NE(read_text(dir + "/bad.log").find("--agents-per-process must be a whole number >= 1 or auto"), std::string::npos)
      << read_text(dir + "/bad.log");
}

// --until-settled ends a run only after the scenario's last timeline event:
// ring_5_obstacles settles on its first goal at ~40 s, its goal moves at
// 60 s; the run must fly to the second goal, not stop at the first.
TEST(SwarmProcesses, LauncherUntilSettledWaitsForTheTimelinesLastEvent) {
  const std::string dir = scratch_dir("launcher_until_settled_timeline");
  Process launcher({"/bin/bash", source_dir() + "/deploy/run_swarm.sh", scenario("ring_5_obstacles.yaml"), "--until-settled",
                    "--agents-per-process", "auto", "--domain", "98", "--run-dir", dir + "/run", "--build-dir", build_dir(),
                    "--quiet"},
                   dir + "/launcher.log");
  ASSERT_EQ(launcher.wait(180.0), 0) << read_text(dir + "/launcher.log");
  const auto s = read_json(dir + "/run/summary.json");
  EXPECT_TRUE(s["settled"].get<bool>());
  EXPECT_GT(s["end_time_s"].get<double>(), 60.0) << "stopped before the goal change at 60 s";
  EXPECT_LT(s["goal_error_m"].get<double>(), 0.05);
  EXPECT_EQ(s["collisions"].get<int>(), 0);
  EXPECT_GT(s["min_pair_separation_m"].get<double>(), 0.3) << "the collision distance";
  // The mission's last goal is the timeline's (6, -6).
  const std::string mission = read_text(dir + "/run/mission.csv");
  EXPECT_NE(mission.find(",goal,2,6,-6,"), std::string::npos) << mission;
  // The five agents in one process answer with one CommandBatch per tick,
  // and lockstep still flies exactly what the in-process run flies.
  InProcessOptions opt;
  opt.stop_when_settled = true;
  opt.duration_s = 300;
  opt.record_every_ticks = 0;
  const RunResult ref = run_in_process(load_scenario(scenario("ring_5_obstacles.yaml")), opt);
  ASSERT_TRUE(ref.settled);
  EXPECT_NEAR(s["settled_at_s"].get<double>(), ref.settled_at, 1e-9);
}

// The launcher's lockstep default publishes agent status every 10th
// cycle, and the recorder keeps every one of them (and every tick).
TEST(SwarmProcesses, LauncherLockstepStatusEveryTenthCycleIsRecordedWhole) {
  const std::string dir = scratch_dir("launcher_status_every");
  Process launcher({"/bin/bash", source_dir() + "/deploy/run_swarm.sh", scenario("paper_delta.yaml"), "--duration", "20",
                    "--domain", "41", "--run-dir", dir + "/run", "--build-dir", build_dir(), "--quiet"},
                   dir + "/launcher.log");
  ASSERT_EQ(launcher.wait(120.0), 0) << read_text(dir + "/launcher.log");
  EXPECT_NE(read_text(dir + "/launcher.log").find("status every 10 cycle(s)"), std::string::npos);
  const auto s = read_json(dir + "/run/summary.json");
  EXPECT_EQ(s["state_ticks_missed"].get<int>(), 0);
  // 20 s at 100 Hz: the agents answer ticks 0..1999 (tick 2000 ends the run),
  // a status on cycles 0, 10, ..., 1990: 200 per agent; the last tick's
  // answer may or may not make it before the recorder stops.
  EXPECT_GE(s["status_samples"].get<int>(), 3 * 200);
  EXPECT_LE(s["status_samples"].get<int>(), 3 * 201);
}

// The recorder is off the per-tick hand-off. It reads the reliable
// state batches (idl/swarm.idl, kTopicStateBatch) and the lockstep simulator
// runs up to kRecorderWindowTicks ahead of its acknowledgements, no further.
// A recorder stopped (SIGSTOP) for 0.6 s, inside its 1 s liveliness lease:
// the ticks on swarm/state go on past the stop by more than a batch (the
// old per-tick acknowledgement let them advance by one) and by no more than
// the window; continued, the recorder has every tick.
TEST(SwarmProcesses, LockstepSimulatorRunsAtMostItsWindowAheadOfAStoppedRecorder) {
  const std::string dir = scratch_dir("recorder_window");
  constexpr int kDomain = 96;
  Swarm swarm(dir, kDomain, scenario("paper_delta.yaml"));
  swarm.start_sim({"--clock", "lockstep", "--min-state-readers", "5", "--duration", "40", "--stats", dir + "/sim_stats.json"});
  for (int id : {1, 2, 3}) swarm.start_agent(id);
  swarm.start_recorder(dir + "/run", {"--duration", "40", "--quiet"});
  dds::ParticipantOptions o;
  o.domain_id = kDomain;
  o.name = "tick_watch";
  dds::Participant participant(o);
  std::atomic<std::uint64_t> newest{0};
  dds::Reader<msg::SwarmState, msg::SwarmStatePubSubType> watch(
      participant, msg::kTopicSwarmState, msg::kQosStreamReader, [&](const msg::SwarmState& st, const dds::fdds::SampleInfo&) {
        if (st.tick() > newest.load()) newest.store(st.tick());
      });
  ASSERT_TRUE(wait_for_sim_time(dir + "/run", 2.0, 60.0)) << read_text(dir + "/ground_station.log");
  swarm.recorder->signal(SIGSTOP);
  const std::uint64_t at_stop = newest.load();
  std::this_thread::sleep_for(std::chrono::milliseconds(600));
  const std::uint64_t after = newest.load();
  swarm.recorder->signal(SIGCONT);
  ASSERT_EQ(swarm.recorder->wait(120.0), 0) << read_text(dir + "/ground_station.log");
  ASSERT_EQ(swarm.sim->wait(60.0), 0) << read_text(dir + "/sim_world.log");
  // The recorder had acknowledged a tick a <= at_stop (+ a sample in flight);
  // the simulator may then publish up to a + window.
  EXPECT_LE(after, at_stop + msg::kRecorderWindowTicks + 2) << "ran past the window";
  EXPECT_GT(after, at_stop + msg::kStateBatchTicks) << "waited for the stopped recorder tick by tick";
  const auto s = read_json(dir + "/run/summary.json");
  EXPECT_TRUE(s["complete"].get<bool>());
  EXPECT_EQ(s["state_ticks_missed"].get<int>(), 0);
  EXPECT_EQ(s["state_samples"].get<int>(), 4001) << "ticks 0..4000";
  std::printf("[ measured ] swarm/state tick %llu at the stop, %llu 0.6 s later (window %u)\n",
              static_cast<unsigned long long>(at_stop), static_cast<unsigned long long>(after), msg::kRecorderWindowTicks);
}

// A command topic per vehicle. sim_world takes a vehicle's command only from
// its own topic: a writer on swarm/vehicle_2/command cannot command vehicle 1
// (what access control permissions rely on, idl/swarm.idl), while the real
// agents 2 and 3 fly.
TEST(SwarmProcesses, CommandOnAnotherVehiclesTopicIsRefused) {
  const std::string dir = scratch_dir("foreign_partition");
  Swarm swarm(dir, 44, scenario("paper_delta.yaml"));
  swarm.start_sim({"--clock", "realtime", "--duration", "3", "--start-timeout", "3", "--stats", dir + "/sim_stats.json"});
  for (int id : {2, 3}) swarm.start_agent(id);
  dds::ParticipantOptions o;
  o.domain_id = 44;
  o.name = "rogue";
  dds::Participant participant(o);
  dds::Writer<msg::ControlCommand, msg::ControlCommandPubSubType> rogue(participant, msg::vehicle_command_topic(2),
                                                                       msg::kQosVehicleWriter);
  msg::ControlCommand c;
  c.vehicle_id(1);
  c.thrust(30.0);  // would throw vehicle 1 upwards
  std::uint64_t sequence = 0;
  for (int i = 0; i < 1000 && swarm.sim->running(); ++i) {
    c.sequence_number(++sequence);
    c.state_tick(sequence);
    rogue.write(c);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_EQ(swarm.sim->wait(30.0), 0) << read_text(dir + "/sim_world.log");
  const auto stats = read_json(dir + "/sim_stats.json");
  EXPECT_EQ(stats["commands_received"]["1"].get<int>(), 0) << stats.dump();
  EXPECT_GT(stats["commands_refused_foreign_partition"].get<int>(), 100) << stats.dump();
  EXPECT_GT(stats["commands_received"]["2"].get<int>(), 100) << stats.dump();
  EXPECT_GT(stats["commands_received"]["3"].get<int>(), 100) << stats.dump();
  EXPECT_NE(read_text(dir + "/sim_world.log").find("refusing a command for vehicle 1 from a writer neither on swarm/vehicle_1/command"),
            std::string::npos);
}

// An agent process hosting several vehicles sends their commands as
// one CommandBatch per cycle, its writer in exactly their partitions. sim_world
// takes from a batch only the commands for those vehicles: a batch writer in
// partition vehicle_2 cannot command vehicle 1, nor can a writer on vehicle 2's
// command topic, while agents 2 and 3 fly from one process.
TEST(SwarmProcesses, CommandBatchCommandsOnlyItsWritersVehicles) {
  const std::string dir = scratch_dir("command_batch");
  Swarm swarm(dir, 99, scenario("paper_delta.yaml"));
  dds::ParticipantOptions o;
  o.domain_id = 99;
  o.name = "rogue";
  dds::Participant participant(o);
  dds::Writer<msg::CommandBatch, msg::CommandBatchPubSubType> rogue_batch(
      participant, msg::kTopicCommandBatch, msg::kQosStreamWriter, std::vector<std::string>{msg::command_partition(2)});
  dds::Writer<msg::ControlCommand, msg::ControlCommandPubSubType> rogue_two(
      participant, msg::vehicle_command_topic(2), msg::kQosVehicleWriter);
  msg::ControlCommand c;
  c.vehicle_id(1);
  c.thrust(30.0);  // would throw vehicle 1 upwards
  msg::CommandBatch batch;
  std::uint64_t sequence = 0;
  auto write_rogue = [&] {
    c.sequence_number(++sequence);
    c.state_tick(sequence);
    batch.commands({c});
    rogue_batch.write(batch);
    rogue_two.write(c);
  };
  // The rogue writes from before sim_world starts, so that its commands also
  // reach sim_world while its node is still being constructed (a command
  // callback then must find every part it uses already made).
  std::atomic<bool> started{false};
  std::thread early([&] {
    for (int i = 0; i < 3000 && !started.load(); ++i) {
      write_rogue();
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  });
  swarm.start_sim({"--clock", "realtime", "--duration", "3", "--start-timeout", "3", "--stats", dir + "/sim_stats.json"});
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  started.store(true);
  early.join();
  std::vector<std::string> a{exe("agents/agent"), scenario("paper_delta.yaml"), "--ids", "2,3"};
  for (auto& arg : swarm.common()) a.push_back(arg);
  swarm.agents.push_back(std::make_unique<Process>(a, dir + "/agents_2_3.log"));
  for (int i = 0; i < 1000 && swarm.sim->running(); ++i) {
    write_rogue();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_EQ(swarm.sim->wait(30.0), 0) << read_text(dir + "/sim_world.log");
  const auto stats = read_json(dir + "/sim_stats.json");
  EXPECT_EQ(stats["commands_received"]["1"].get<int>(), 0) << stats.dump();
  // Both rogues' samples, each refused (1000 tries in 3 s of flight: > 2 x 100).
  EXPECT_GT(stats["commands_refused_foreign_partition"].get<int>(), 200) << stats.dump();
  EXPECT_GT(stats["commands_received"]["2"].get<int>(), 100) << stats.dump();
  EXPECT_GT(stats["commands_received"]["3"].get<int>(), 100) << stats.dump();
  // Vehicles 2 and 3 came in batches (one sample for both), not one by one:
  // the single-command samples are the rogue's alone.
  const int batches = stats["command_samples"]["batch"].get<int>();
  const int singles = stats["command_samples"]["single"].get<int>();
  EXPECT_GE(batches, stats["commands_received"]["2"].get<int>()) << stats.dump();
  EXPECT_LE(singles, static_cast<int>(sequence)) << "the agents' commands came one by one: " << stats.dump();
  std::printf("[ measured ] %d batches, %d single commands; received 2: %d, 3: %d; refused %d\n", batches, singles,
              stats["commands_received"]["2"].get<int>(), stats["commands_received"]["3"].get<int>(),
              stats["commands_refused_foreign_partition"].get<int>());
}

// Bad input to an executable: a clear one-line error and a non-zero exit, no crash.
TEST(SwarmProcesses, BadScenarioIsAClearError) {
  const std::string dir = scratch_dir("bad_scenario");
  std::ofstream(dir + "/bad.yaml") << "vehicles:\n  - {id: 1, position: [0, 0]}\nformation: {distances: [[0]]}\ngoal: {x: .nan, y: 0}\n";
  for (const std::string e : {"sim_world/sim_world", "ground_station/ground_station"}) {
    std::vector<std::string> argv{exe(e)};
    if (e.find("ground") != std::string::npos) argv.push_back("record");
    argv.push_back(dir + "/bad.yaml");
    argv.push_back("--domain");
    argv.push_back("64");
    Process p(argv, dir + "/out.log");
    EXPECT_EQ(p.wait(30.0), 2) << e;
    EXPECT_NE(read_text(dir + "/out.log").find("goal"), std::string::npos) << read_text(dir + "/out.log");
  }
  Process missing({exe("agents/agent"), dir + "/nope.yaml", "--id", "1", "--domain", "64"}, dir + "/missing.log");
  EXPECT_EQ(missing.wait(30.0), 2);
  EXPECT_NE(read_text(dir + "/missing.log").find("cannot open"), std::string::npos);
}

}  // namespace
}  // namespace swarm::test
