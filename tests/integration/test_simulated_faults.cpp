// Latency and loss in simulated time (sim_world --state-faults /
// --command-faults, core/link_faults.hpp) flown by the real processes in
// lockstep: deterministic from the seeds, equal to the in-process runner with
// the same model, and acting on the law. Domains 205-218.
#include <gtest/gtest.h>

#include <map>

#include "core/inprocess_run.hpp"
#include "core/link_faults.hpp"
#include "core/scenario.hpp"
#include "process_harness.hpp"

namespace swarm::test {
namespace {

struct FaultedRun {
  std::string run_dir;
  nlohmann::json summary;
  nlohmann::json stats;
};

// sim_world + agents 1..3 + recorder in lockstep for `duration` simulated seconds.
FaultedRun fly(const std::string& name, int domain, const std::vector<std::string>& fault_args, double duration,
               const std::string& scenario_file = "paper_delta.yaml") {
  const std::string dir = scratch_dir(name);
  Swarm swarm(dir, domain, scenario(scenario_file));
  std::vector<std::string> sim_args{"--clock", "lockstep", "--min-state-readers", "4", "--duration",
                                    std::to_string(duration), "--stats", dir + "/sim_stats.json"};
  for (const auto& a : fault_args) sim_args.push_back(a);
  swarm.start_sim(sim_args);
  for (int id : {1, 2, 3}) swarm.start_agent(id);
  swarm.start_recorder(dir + "/run", {"--duration", std::to_string(duration), "--quiet"});
  EXPECT_EQ(swarm.recorder->wait(180.0), 0) << read_text(dir + "/ground_station.log");
  EXPECT_EQ(swarm.sim->wait(30.0), 0) << read_text(dir + "/sim_world.log");
  FaultedRun r{dir + "/run", read_json(dir + "/run/summary.json"), read_json(dir + "/sim_stats.json")};
  return r;
}

// states.csv rows by time stamp (the first column).
std::map<std::string, std::string> rows_by_time(const std::string& run_dir) {
  std::map<std::string, std::string> rows;
  std::ifstream in(run_dir + "/states.csv");
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const auto comma = line.find(',', line.find(',') + 1);  // t,id
    rows[line.substr(0, comma)] += line + "\n";
  }
  return rows;
}

// Every row the two runs both recorded is the same, and each recorded (nearly) every tick.
void expect_same_states(const std::string& a, const std::string& b, std::size_t ticks) {
  const auto ra = rows_by_time(a), rb = rows_by_time(b);
  // The recorder is not part of the lockstep handshake: it may miss a sample
  // (best effort), but not many on this transport.
  EXPECT_GE(ra.size(), 3 * ticks * 99 / 100);
  EXPECT_GE(rb.size(), 3 * ticks * 99 / 100);
  std::size_t compared = 0;
  for (const auto& [key, row] : ra) {
    const auto it = rb.find(key);
    if (it == rb.end()) continue;
    ASSERT_EQ(row, it->second) << "first difference at " << key;
    ++compared;
  }
  EXPECT_GE(compared, 3 * ticks * 98 / 100);
}

// How many of the rows both runs recorded differ.
std::size_t differing_rows(const std::string& a, const std::string& b) {
  const auto ra = rows_by_time(a), rb = rows_by_time(b);
  std::size_t differ = 0;
  for (const auto& [key, row] : ra) {
    const auto it = rb.find(key);
    if (it != rb.end() && it->second != row) ++differ;
  }
  return differ;
}

const std::vector<std::string> kFaults{"--state-faults", "delay=30,jitter=20,drop=0.2,seed=3", "--command-faults",
                                       "delay=20,jitter=5,drop=0.1,burst=100@0.05,seed=4"};

// Same specs and seeds -> identical states.csv; another seed differs.
TEST(SimulatedFaults, SameSeedsSameStatesOtherSeedDiffers) {
  const auto a = fly("simfaults_seed_a", 205, kFaults, 20);
  const auto b = fly("simfaults_seed_b", 206, kFaults, 20);
  expect_same_states(a.run_dir, b.run_dir, 2001);
  auto other = kFaults;
  other[1] = "delay=30,jitter=20,drop=0.2,seed=99";
  const auto c = fly("simfaults_seed_c", 207, other, 20);
  EXPECT_GT(differing_rows(a.run_dir, c.run_dir), 1000u);
  // The faults were on: about 20 % of the neighbour states (per link j -> i:
  // 3 vehicles x 2 neighbours x 2001 ticks) and 10 % + bursts of the commands lost.
  const auto& f = a.stats["simulated_faults"];
  EXPECT_NEAR(f["states_lost"].get<double>() / (6 * 2001), 0.2, 0.03) << f.dump();
  EXPECT_GT(f["commands_lost"].get<double>() / f["commands_sent"].get<double>(), 0.1) << f.dump();
  EXPECT_LT(f["commands_lost"].get<double>() / f["commands_sent"].get<double>(), 0.25) << f.dump();
  EXPECT_EQ(a.stats["simulated_faults"].dump(), b.stats["simulated_faults"].dump());
}

// A fault-free spec is the fault-free run bit for bit, and a
// 200 ms state delay changes the trajectory.
TEST(SimulatedFaults, FaultFreeSpecIsTheFaultFreeRunAnd200msDelayActsOnTheLaw) {
  const auto plain = fly("simfaults_plain", 208, {}, 20);
  const auto zero = fly("simfaults_zero", 209, {"--state-faults", "delay=0,drop=0,seed=7", "--command-faults", "seed=8"}, 20);
  expect_same_states(plain.run_dir, zero.run_dir, 2001);
  const auto delayed = fly("simfaults_200ms", 210, {"--state-faults", "delay=200,seed=1"}, 20);
  EXPECT_GT(differing_rows(plain.run_dir, delayed.run_dir), 3000u);
  EXPECT_EQ(delayed.stats["simulated_faults"]["states_lost"].get<int>(), 0);
  // Own state is onboard: the agents command from the first tick, on their
  // own state alone until their neighbours' first states arrive 20 ticks later.
  EXPECT_EQ(delayed.stats["simulated_faults"]["answers_not_commanding"].get<int>(), 0);
  EXPECT_EQ(delayed.stats["simulated_faults"]["neighbours_stale"].get<int>(), 3 * 2 * 20);
}

// The processes reproduce the in-process runner with the same model.
TEST(SimulatedFaults, LockstepProcessesMatchTheInProcessModel) {
  const auto run = fly("simfaults_inprocess", 211, kFaults, 40);
  const Scenario sc = load_scenario(scenario("paper_delta.yaml"));
  InProcessOptions opt;
  opt.duration_s = 40;
  opt.record_every_ticks = 0;
  opt.state_faults = LinkFaultSpec::parse(kFaults[1]);
  opt.command_faults = LinkFaultSpec::parse(kFaults[3]);
  const RunResult ref = run_in_process(sc, opt);
  const auto& f = run.stats["simulated_faults"];
  EXPECT_EQ(f["states_lost"].get<double>(), static_cast<double>(ref.link_faults.states_lost));
  // The in-process runner also lets the agents answer the last tick, which
  // sim_world publishes and ends on: up to 3 commands more.
  EXPECT_NEAR(f["commands_lost"].get<double>(), static_cast<double>(ref.link_faults.commands_lost), 3);
  EXPECT_NEAR(f["commands_applied"].get<double>(), static_cast<double>(ref.link_faults.commands_applied), 3);
  EXPECT_NEAR(f["answers_not_commanding"].get<double>(), static_cast<double>(ref.link_faults.answers_not_commanding), 3);
  for (const auto& p : ref.final_metrics.pairs) {
    bool found = false;
    for (const auto& q : run.summary["pairs"]) {
      if (q["i"].get<unsigned>() == p.id_i && q["j"].get<unsigned>() == p.id_j) {
        EXPECT_NEAR(q["distance_m"].get<double>(), p.distance, 1e-5);  // summary.json: 6 digits
        found = true;
      }
    }
    EXPECT_TRUE(found);
  }
}

// Only vehicle 2's link is bad (every command lost): it never
// leaves the ground, the others fly, and the agents all keep answering.
TEST(SimulatedFaults, VehiclesTargetsOneLink) {
  const auto run = fly("simfaults_vehicle2", 212, {"--command-faults", "drop=1,vehicles=2"}, 10);
  const auto& f = run.stats["simulated_faults"];
  EXPECT_EQ(f["commands_lost"].get<int>(), 1000) << f.dump();  // ticks 0..999 answered by agent 2
  EXPECT_EQ(f["commands_applied"].get<int>(), 2000) << f.dump();
  // The last tick's three rows: t,id,...,mode.
  std::vector<std::string> lines;
  {
    std::ifstream in(run.run_dir + "/states.csv");
    std::string line;
    while (std::getline(in, line)) if (!line.empty()) lines.push_back(line);
  }
  ASSERT_GT(lines.size(), 3u);
  int checked = 0;
  for (std::size_t i = lines.size() - 3; i < lines.size(); ++i) {
    const std::string& line = lines[i];
    const auto first = line.find(',');
    const std::string id = line.substr(first + 1, line.find(',', first + 1) - first - 1);
    const std::string mode = line.substr(line.rfind(',') + 1);
    EXPECT_EQ(mode, id == "2" ? "waiting" : "active") << line;
    ++checked;
  }
  EXPECT_EQ(checked, 3);
}

// Usage errors exit 2 with one line naming the problem.
TEST(SimulatedFaults, BadSpecsAndRealtimeAreUsageErrors) {
  const std::string dir = scratch_dir("simfaults_usage");
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases{
      {{"--clock", "lockstep", "--state-faults", "delay=fast"}, "delay=fast"},
      {{"--clock", "lockstep", "--command-faults", "burst=200"}, "burst"},
      {{"--clock", "realtime", "--state-faults", "delay=50"}, "lockstep"},
  };
  int n = 0;
  for (const auto& [args, needle] : cases) {
    std::vector<std::string> argv{exe("sim_world/sim_world"), scenario("paper_delta.yaml"), "--domain", "213"};
    for (const auto& a : args) argv.push_back(a);
    const std::string log = dir + "/usage_" + std::to_string(n++) + ".log";
    Process p(argv, log);
    EXPECT_EQ(p.wait(30.0), 2) << read_text(log);
    EXPECT_NE(read_text(log).find(needle), std::string::npos) << read_text(log);
  }
}

// The launcher hands the specs to sim_world in lockstep (simulated time),
// and refuses what the wire layer cannot do.
TEST(SimulatedFaults, LauncherAppliesTheSpecsInSimulatedTime) {
  const std::string dir = scratch_dir("simfaults_launcher");
  Process launcher({"/bin/bash", source_dir() + "/deploy/run_swarm.sh", scenario("paper_delta.yaml"), "--duration", "5",
                    "--domain", "214", "--state-faults", "delay=50,drop=0.2,seed=1", "--command-faults",
                    "drop=0.5,vehicles=3", "--run-dir", dir + "/run", "--build-dir", build_dir(), "--quiet"},
                   dir + "/launcher.log");
  ASSERT_EQ(launcher.wait(120.0), 0) << read_text(dir + "/launcher.log");
  const auto stats = read_json(dir + "/run/sim_stats.json");
  const auto& f = stats["simulated_faults"];
  EXPECT_EQ(f["state_faults"].get<std::string>(), "delay=50,jitter=0,drop=0.2,seed=1") << f.dump();
  EXPECT_GT(f["states_lost"].get<int>(), 6 * 501 / 10) << f.dump();  // 20 % of 3 x 2 links x 501 ticks
  // Only vehicle 3's commands are dropped: about 250 of its 500 answers.
  EXPECT_GT(f["commands_lost"].get<int>(), 180) << f.dump();
  EXPECT_LT(f["commands_lost"].get<int>(), 320) << f.dump();
  for (const auto& [args, needle] : std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"--clock", "realtime", "--command-faults", "vehicles=2-3,drop=0.1"}, "not ranges"},
           {{"--clock", "realtime", "--fault-layer", "sim"}, "needs --clock lockstep"}}) {
    std::vector<std::string> argv{"/bin/bash", source_dir() + "/deploy/run_swarm.sh", scenario("paper_delta.yaml"),
                                  "--domain", "214", "--build-dir", build_dir()};
    for (const auto& a : args) argv.push_back(a);
    Process p(argv, dir + "/refused.log");
    EXPECT_EQ(p.wait(30.0), 2) << read_text(dir + "/refused.log");
    EXPECT_NE(read_text(dir + "/refused.log").find(needle), std::string::npos) << read_text(dir + "/refused.log");
  }
}

// The sweep in process: a cell per (delay, drop, seed), mean/worst tables and
// the boundary file; deterministic, so the same command gives the same table.
TEST(SimulatedFaults, InProcessSweepTabulatesSeedsAndTheBoundary) {
#ifdef SWARM_NO_BENCH
  GTEST_SKIP() << "built with SWARM_BUILD_BENCH=OFF (e.g. deploy/sanitize.sh): no bench/inprocess_faults to sweep with";
#endif
  const std::string dir = scratch_dir("simfaults_sweep");
  auto sweep = [&](const std::string& out) {
    Process p({"/bin/bash", source_dir() + "/deploy/robustness_sweep.sh", scenario("paper_delta.yaml"), "--in-process",
               "--delays", "0,200", "--drops", "0,0.3", "--seeds", "1,2", "--duration", "70", "--out", out,
               "--build-dir", build_dir()},
              out + ".log");
    return p.wait(120.0);
  };
  ASSERT_EQ(sweep(dir + "/a"), 0) << read_text(dir + "/a.log");
  ASSERT_EQ(sweep(dir + "/b"), 0) << read_text(dir + "/b.log");
  const std::string cells = read_text(dir + "/a/sweep_cells.csv");
  EXPECT_EQ(cells, read_text(dir + "/b/sweep_cells.csv"));
  EXPECT_NE(cells.find("0,0,2,0,"), std::string::npos) << cells;      // fault-free: both seeds ok
  EXPECT_NE(cells.find("200,0,2,2,"), std::string::npos) << cells;    // 200 ms: both seeds fail
  const std::string boundary = read_text(dir + "/a/boundary.dat");
  EXPECT_NE(boundary.find("\n0 0 200\n"), std::string::npos) << boundary;
  for (const char* png : {"sweep_settle_time.png", "sweep_final_error.png", "sweep_min_separation.png"})
    EXPECT_TRUE(std::filesystem::exists(dir + "/a/" + png)) << png;
}

}  // namespace
}  // namespace swarm::test
