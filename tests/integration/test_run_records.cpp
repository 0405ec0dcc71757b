// What a run leaves behind (multi-process tier): summary.json and
// sim_stats.json as files other tools read, the recorder's end conditions,
// lockstep completeness, realtime slip and no shared memory. Domains 160-175.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <thread>

#include "process_harness.hpp"
#include "swarm_msgs/swarm.h"

namespace swarm::test {
namespace {

using Clock = std::chrono::steady_clock;

double wall_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// A copy of a scenario with another name.
std::string renamed_scenario(const std::string& dir, const std::string& base, const std::string& yaml_name) {
  std::string text = read_text(scenario(base));
  const auto at = text.find("name: ");
  text.replace(at, text.find('\n', at) - at, "name: " + yaml_name);
  const std::string path = dir + "/renamed.yaml";
  std::ofstream(path) << text;
  return path;
}

// `ground_station record --idle-timeout 3` on an empty domain never
// stopped: the timeout only counted once a state had arrived.
TEST(RunRecords, RecorderOnAnEmptyDomainStopsAfterItsIdleTimeout) {
  const std::string dir = scratch_dir("idle_timeout_empty_domain");
  Swarm swarm(dir, 160, scenario("paper_delta.yaml"));
  const auto start = Clock::now();
  swarm.start_recorder(dir + "/run", {"--idle-timeout", "3", "--quiet"});
  const int rc = swarm.recorder->wait(30.0);
  const double wall = wall_since(start);
  ASSERT_EQ(rc, 0) << "still running after 30 s (or failed): " << read_text(dir + "/ground_station.log");
  EXPECT_GE(wall, 3.0);
  const auto s = read_json(dir + "/run/summary.json");
  EXPECT_EQ(s["end_reason"].get<std::string>(), "no states for 3 s");
  EXPECT_EQ(s["state_samples"].get<int>(), 0);
}

// summary.json and sim_stats.json were written by hand and did not
// escape the scenario name: a name with a quote made both unreadable.
TEST(RunRecords, ScenarioNameWithQuotesGivesValidJsonFiles) {
  const std::string dir = scratch_dir("json_scenario_name");
  const std::string name = R"(delta "quoted" \ back)";
  Swarm swarm(dir, 161, renamed_scenario(dir, "paper_delta.yaml", "'delta \"quoted\" \\ back'"));
  swarm.start_recorder(dir + "/run", {"--duration", "0.5", "--quiet"});
  // No agents: the simulator starts after its start timeout; by then the
  // recorder (already recording) has matched it.
  ASSERT_TRUE(wait_for_text(dir + "/ground_station.log", "recording to", 30.0)) << read_text(dir + "/ground_station.log");
  swarm.start_sim({"--clock", "lockstep", "--start-timeout", "3", "--min-state-readers", "1", "--duration", "1",
                   "--stats", dir + "/sim_stats.json"});
  ASSERT_EQ(swarm.sim->wait(60.0), 0) << read_text(dir + "/sim_world.log");
  ASSERT_EQ(swarm.recorder->wait(30.0), 0) << read_text(dir + "/ground_station.log");
  nlohmann::json stats, summary;
  ASSERT_NO_THROW(stats = read_json(dir + "/sim_stats.json")) << read_text(dir + "/sim_stats.json");
  ASSERT_NO_THROW(summary = read_json(dir + "/run/summary.json")) << read_text(dir + "/run/summary.json");
  EXPECT_EQ(stats["scenario"].get<std::string>(), name);
  EXPECT_EQ(summary["scenario"].get<std::string>(), name);
  EXPECT_EQ(stats["states_published"].get<int>(), 101);
}

// Both JSON files say what made them (process/provenance.hpp): the build's
// commit, contract and build type, the writer's own command line, and, from
// the launcher's commands.txt in their directory, every process of the run.
TEST(RunRecords, JsonFilesRecordTheirProvenance) {
  const std::string dir = scratch_dir("json_provenance");
  const std::string run = dir + "/run";
  std::filesystem::create_directories(run);
  const std::string launcher_line = "build/agents/agent paper_delta.yaml --ids 1";
  std::ofstream(run + "/commands.txt") << launcher_line << "\n";
  Swarm swarm(dir, 165, scenario("paper_delta.yaml"));
  swarm.start_recorder(run, {"--duration", "0.5", "--quiet"});
  ASSERT_TRUE(wait_for_text(dir + "/ground_station.log", "recording to", 30.0)) << read_text(dir + "/ground_station.log");
  swarm.start_sim({"--clock", "lockstep", "--start-timeout", "3", "--min-state-readers", "1", "--duration", "1",
                   "--stats", run + "/sim_stats.json"});
  ASSERT_EQ(swarm.sim->wait(60.0), 0) << read_text(dir + "/sim_world.log");
  ASSERT_EQ(swarm.recorder->wait(30.0), 0) << read_text(dir + "/ground_station.log");
  const auto stats = read_json(run + "/sim_stats.json")["provenance"];
  const auto summary = read_json(run + "/summary.json")["provenance"];
  for (const auto* p : {&stats, &summary}) {
    EXPECT_EQ((*p)["contract_version"].get<unsigned>(), msg::kContractVersion) << "fastddsgen's constant of idl/swarm.idl";
    EXPECT_EQ((*p)["commit"].get<std::string>().size() == 40 || (*p)["commit"] == "unknown", true) << (*p)["commit"];
    EXPECT_FALSE((*p)["build_type"].get<std::string>().empty());
    ASSERT_EQ((*p)["run_command_lines"].size(), 1u) << p->dump();
    EXPECT_EQ((*p)["run_command_lines"][0].get<std::string>(), launcher_line);
  }
  EXPECT_EQ(stats["commit"], summary["commit"]) << "one build";
  const auto args = [](const nlohmann::json& p) { return p["command_line"].get<std::vector<std::string>>(); };
  const auto sim_args = args(stats), recorder_args = args(summary);
  ASSERT_GE(sim_args.size(), 2u);
  EXPECT_NE(sim_args[0].find("sim_world"), std::string::npos);
  EXPECT_EQ(std::count(sim_args.begin(), sim_args.end(), run + "/sim_stats.json"), 1) << "every argument, as given";
  ASSERT_GE(recorder_args.size(), 2u);
  EXPECT_NE(recorder_args[0].find("ground_station"), std::string::npos);
  EXPECT_EQ(std::count(recorder_args.begin(), recorder_args.end(), "record"), 1);
}

// A lockstep paper_delta whose recorder is stopped (SIGSTOP) for `stop_s` of
// wall time once it has recorded something, then continued.
nlohmann::json lockstep_with_stalled_recorder(const std::string& dir, int domain, double stop_s,
                                              std::vector<std::string> sim_extra, int* recorder_rc) {
  Swarm swarm(dir, domain, scenario("paper_delta.yaml"));
  std::vector<std::string> sim{"--clock", "lockstep", "--min-state-readers", "4", "--duration", "400",
                               "--stats", dir + "/sim_stats.json"};
  sim.insert(sim.end(), sim_extra.begin(), sim_extra.end());
  swarm.start_sim(sim);
  for (int id : {1, 2, 3}) swarm.start_agent(id);
  swarm.start_recorder(dir + "/run", {"--duration", "300", "--quiet"});
  EXPECT_TRUE(wait_for_sim_time(dir + "/run", 0.01, 60.0)) << read_text(dir + "/ground_station.log");
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  swarm.recorder->signal(SIGSTOP);
  std::this_thread::sleep_for(std::chrono::duration<double>(stop_s));
  swarm.recorder->signal(SIGCONT);
  *recorder_rc = swarm.recorder->wait(240.0);
  return read_json(dir + "/run/summary.json");
}

// "Under load the recorder missed 433 of 25,001 lockstep ticks":
// the recorder was not part of the lockstep handshake, so a recorder
// descheduled for a moment lost whatever overflowed its history. Now it reads
// the reliable state batches and the simulator runs at most
// kRecorderWindowTicks ahead of its acknowledgements: a recorder stopped for
// 0.5 s (less than the 1 s liveliness lease) still gets every tick.
TEST(RunRecords, LockstepRecorderGetsEveryTickThroughAStall) {
  const std::string dir = scratch_dir("lockstep_recorder_stall");
  int rc = -1;
  const auto s = lockstep_with_stalled_recorder(dir, 162, 0.5, {}, &rc);
  EXPECT_EQ(rc, 0) << read_text(dir + "/ground_station.log");
  EXPECT_EQ(s["state_ticks_missed"].get<int>(), 0);
  EXPECT_EQ(s["late_start_ticks"].get<int>(), 0);
  EXPECT_TRUE(s["complete"].get<bool>());
  EXPECT_EQ(s["state_samples"].get<int>(), 30001) << "ticks 0..30000";
}

// ... and when the simulator had to go on without it (here: it waits only
// 0.2 s for an answer, the recorder is stopped 4 s, past its 1 s liveliness
// lease), the record has a hole and ground_station says so in its exit code
// (5), not only in summary.json. The hole needs the simulator to run further
// ahead than the reliable batch writer keeps (64 batches, 1024 ticks) plus
// what the stopped process's socket holds: 4 s is ~4 x that at 10x real time.
TEST(RunRecords, LockstepRecordWithAHoleExitsIncomplete) {
  const std::string dir = scratch_dir("lockstep_recorder_hole");
  int rc = -1;
  const auto s = lockstep_with_stalled_recorder(dir, 163, 4.0, {"--answer-timeout", "0.2"}, &rc);
  EXPECT_EQ(rc, 5) << read_text(dir + "/ground_station.log");
  EXPECT_GT(s["state_ticks_missed"].get<int>(), 0);
  EXPECT_FALSE(s["complete"].get<bool>());
  EXPECT_GE(read_json(dir + "/sim_stats.json")["recorder_timeouts"].get<int>(), 1);
}

// "When sim_world stalled ~0.8 s it ran the missed ticks in a burst,
// commands looked stale in simulated time and every vehicle went into
// failsafe." sim_world is stopped (SIGSTOP) for 0.8 s in a realtime flight:
// it must slip (simulated time falls behind, no catch-up burst), no vehicle
// may enter failsafe, and the slow second must be in sim_stats.json and in
// summary.json with the late ticks. Compared with what the simulator itself
// reports, so a loaded machine (which slips more) passes too.
TEST(RunRecords, RealtimeSimulatorThatStallsSlipsInsteadOfBursting) {
  const std::string dir = scratch_dir("realtime_stall_slips");
  Swarm swarm(dir, 166, scenario("paper_delta.yaml"));
  swarm.start_sim({"--clock", "realtime", "--min-state-readers", "4", "--duration", "8", "--stats", dir + "/sim_stats.json"});
  for (int id : {1, 2, 3}) swarm.start_agent(id);
  swarm.start_recorder(dir + "/run", {"--duration", "7.9", "--quiet"});
  ASSERT_TRUE(wait_for_sim_time(dir + "/run", 2.0, 60.0)) << read_text(dir + "/ground_station.log");
  swarm.sim->signal(SIGSTOP);
  std::this_thread::sleep_for(std::chrono::milliseconds(800));
  swarm.sim->signal(SIGCONT);
  ASSERT_EQ(swarm.sim->wait(60.0), 0) << read_text(dir + "/sim_world.log");
  ASSERT_EQ(swarm.recorder->wait(30.0), 0) << read_text(dir + "/ground_station.log");
  const auto stats = read_json(dir + "/sim_stats.json");
  const double wall = stats["wall_time_s"].get<double>(), sim_time = stats["sim_time_s"].get<double>();
  const double slipped = stats["slipped_s"].get<double>();
  EXPECT_GE(slipped, 0.7) << "the 0.8 s stop slipped the schedule";
  EXPECT_GE(stats["late_ticks"].get<int>(), 1);
  EXPECT_LE(stats["longest_burst_ticks"].get<int>(), 3) << "missed ticks ran back to back";
  EXPECT_NEAR(sim_time / (wall - slipped), 1.0, 0.05) << "paced in real time apart from the slip";
  EXPECT_LT(sim_time / wall, 1.0);
  EXPECT_LT(stats["real_time_factor_min_1s"].get<double>(), 0.95);
  EXPECT_GE(stats["slow_windows"].get<int>(), 1);

  const auto s = read_json(dir + "/run/summary.json");
  EXPECT_EQ(s["failsafe_events"].get<int>(), 0) << read_text(dir + "/run/events.csv");
  EXPECT_EQ(s["collisions"].get<int>(), 0);
  EXPECT_GE(s["recorded_late_ticks"].get<int>(), 1);
  EXPECT_LE(s["recorded_late_ticks"].get<int>(), stats["late_ticks"].get<int>())
      << "the recorded span is part of the simulator's run";
  EXPECT_GE(s["recorded_slow_windows"].get<int>(), 1);
  EXPECT_LT(s["recorded_real_time_factor_min_1s"].get<double>(), 0.95);
  EXPECT_LT(s["recorded_real_time_factor"].get<double>(), 1.0);
}

// Fast DDS shared-memory files in /dev/shm that the given processes map.
std::set<std::string> shm_files_of(const std::vector<pid_t>& pids) {
  std::set<std::string> files;
  for (pid_t pid : pids) {
    std::ifstream maps("/proc/" + std::to_string(pid) + "/maps");
    std::string line;
    while (std::getline(maps, line)) {
      const auto at = line.find("/dev/shm/");
      if (at == std::string::npos) continue;
      const std::string name = line.substr(at + 9);
      if (name.rfind("fastrtps_", 0) == 0 || name.rfind("fast_datasharing_", 0) == 0) files.insert(name);
    }
  }
  return files;
}

// "six agent processes aborted ... interprocess_exception ...
// Interprocess mutex timeout ... /dev/shm held ~300 stale segments from
// earlier killed processes". No process maps Fast DDS shared memory any more
// (dds/participant.cpp: UDP only, no data sharing), so a swarm killed with
// SIGKILL leaves no lock behind, and the next swarm on the same domain flies
// to the end with every process alive.
TEST(RunRecords, NoProcessMapsSharedMemorySoAKilledSwarmLeavesNoLockBehind) {
  const std::string dir = scratch_dir("stale_shm");
  {
    Swarm killed(dir, 167, scenario("paper_delta.yaml"));
    killed.start_sim({"--clock", "realtime", "--min-state-readers", "4", "--duration", "0"}, "killed_sim_world.log");
    for (int id : {1, 2, 3}) killed.start_agent(id, {}, "_killed");
    killed.start_recorder(dir + "/killed_run", {"--quiet"}, "killed_ground_station.log");
    ASSERT_TRUE(wait_for_sim_time(dir + "/killed_run", 3.0, 90.0)) << read_text(dir + "/killed_sim_world.log");
    std::vector<pid_t> pids{killed.sim->pid(), killed.recorder->pid()};
    for (auto& a : killed.agents) pids.push_back(a->pid());
    const std::set<std::string> mapped = shm_files_of(pids);
    std::string names;
    for (const auto& f : mapped) names += " " + f;
    EXPECT_TRUE(mapped.empty()) << mapped.size() << " Fast DDS shared-memory files mapped:" << names;
    killed.sim->signal(SIGKILL);
    killed.recorder->signal(SIGKILL);
    for (auto& a : killed.agents) a->signal(SIGKILL);
    for (auto& a : killed.agents) a->wait(5.0);
    killed.sim->wait(5.0);
    killed.recorder->wait(5.0);
  }
  Swarm swarm(dir, 167, scenario("paper_delta.yaml"));
  swarm.start_sim({"--clock", "lockstep", "--min-state-readers", "4", "--duration", "200"});
  for (int id : {1, 2, 3}) swarm.start_agent(id);
  swarm.start_recorder(dir + "/run", {"--until-settled", "--duration", "150", "--quiet"});
  ASSERT_EQ(swarm.recorder->wait(180.0), 0) << read_text(dir + "/ground_station.log");
  EXPECT_TRUE(read_json(dir + "/run/summary.json")["settled"].get<bool>());
  EXPECT_TRUE(swarm.sim->running()) << read_text(dir + "/sim_world.log");
  for (auto& a : swarm.agents) EXPECT_TRUE(a->running());
}

// Out-of-bounds events were in events.csv but not counted in
// summary.json. The world's ceiling (0.8 m) is below the altitude set point
// (1 m): every vehicle leaves the limits once, on its climb.
TEST(RunRecords, OutOfBoundsEventsAreCountedInTheSummary) {
  const std::string dir = scratch_dir("out_of_bounds_count");
  std::string text = read_text(scenario("paper_delta.yaml"));
  const std::string limits = "limits: {x: [-20, 20], y: [-20, 20], z: [0, 20]}";
  ASSERT_NE(text.find(limits), std::string::npos);
  text.replace(text.find(limits), limits.size(), "limits: {x: [-20, 20], y: [-20, 20], z: [0, 0.8]}");
  std::ofstream(dir + "/low_ceiling.yaml") << text;
  Swarm swarm(dir, 168, dir + "/low_ceiling.yaml");
  swarm.start_sim({"--clock", "lockstep", "--min-state-readers", "4", "--duration", "20"});
  for (int id : {1, 2, 3}) swarm.start_agent(id);
  swarm.start_recorder(dir + "/run", {"--duration", "10", "--quiet"});
  ASSERT_EQ(swarm.recorder->wait(120.0), 0) << read_text(dir + "/ground_station.log");
  const std::string events = read_text(dir + "/run/events.csv");
  std::size_t rows = 0;
  for (std::size_t at = events.find(",out_of_bounds,"); at != std::string::npos; at = events.find(",out_of_bounds,", at + 1)) ++rows;
  EXPECT_GE(rows, 3u) << events;
  EXPECT_EQ(read_json(dir + "/run/summary.json")["out_of_bounds_events"].get<std::size_t>(), rows);
}

}  // namespace
}  // namespace swarm::test
