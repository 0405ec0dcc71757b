// Robustness of the real processes (multi-process tier, label multiprocess):
// network faults, kill -9 and restart of an agent, of the ground station and
// of the simulator. Each test runs on its own DDS domain (151-156).
//
// Clocks. In lockstep the simulator waits for every live agent's answer, so
// network delay only stretches wall time and a lost state or command is
// recovered by the tick's retransmission: the lockstep test proves the
// protocol loses nothing (the faulted run reproduces the fault-free
// in-process trajectory tick for tick). In realtime the delay is in the
// control loop (sense-to-actuate ~ 2 x 50 ms): that test proves the law
// still converges with the latency and loss the issue names.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "core/inprocess_run.hpp"
#include "core/scenario.hpp"
#include "process_harness.hpp"

namespace swarm::test {
namespace {

using Clock = std::chrono::steady_clock;

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;  // complete lines only
  std::size_t lines = 0;                       // newline-terminated lines, header included
  bool ends_with_newline = true;
  std::size_t bad_rows = 0;                    // rows whose field count differs from the header's
};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream ss(line);
  std::string f;
  while (std::getline(ss, f, ',')) fields.push_back(f);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

Csv read_csv(const std::string& path) {
  Csv csv;
  const std::string text = read_text(path);
  csv.ends_with_newline = text.empty() || text.back() == '\n';
  std::size_t start = 0;
  while (true) {
    const std::size_t end = text.find('\n', start);
    if (end == std::string::npos) break;
    const std::string line = text.substr(start, end - start);
    start = end + 1;
    ++csv.lines;
    if (csv.header.empty()) {
      csv.header = split(line);
      continue;
    }
    auto fields = split(line);
    if (fields.size() != csv.header.size()) ++csv.bad_rows;
    csv.rows.push_back(std::move(fields));
  }
  return csv;
}

int column(const Csv& csv, const std::string& name) {
  const auto it = std::find(csv.header.begin(), csv.header.end(), name);
  return it == csv.header.end() ? -1 : static_cast<int>(it - csv.header.begin());
}

struct Event {
  double t;
  std::string kind;
  int vehicle;
};

std::vector<Event> read_events(const std::string& run_dir) {
  std::vector<Event> out;
  for (const auto& r : read_csv(run_dir + "/events.csv").rows)
    if (r.size() >= 3) out.push_back({std::atof(r[0].c_str()), r[1], std::atoi(r[2].c_str())});
  return out;
}

const Event* find_event(const std::vector<Event>& events, const std::string& kind, int vehicle, double after = -1) {
  for (const auto& e : events)
    if (e.kind == kind && e.vehicle == vehicle && e.t > after) return &e;
  return nullptr;
}

int count_kind(const std::vector<Event>& events, const std::string& prefix) {
  return static_cast<int>(std::count_if(events.begin(), events.end(),
                                        [&](const Event& e) { return e.kind.rfind(prefix, 0) == 0; }));
}

// Polls until `predicate` holds; false after `timeout_s` wall seconds.
template <typename Predicate>
bool eventually(double timeout_s, Predicate predicate, double poll_s = 0.05) {
  const auto until = Clock::now() + std::chrono::duration<double>(timeout_s);
  while (Clock::now() < until) {
    if (predicate()) return true;
    std::this_thread::sleep_for(std::chrono::duration<double>(poll_s));
  }
  return predicate();
}

double wall_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// ---------------------------------------------------------------- faults

// Lockstep, 20 % loss each way plus 0-2 ms jitter (reordering), to
// convergence. The faulted run must fly exactly the fault-free trajectory:
// at the tick the ground station stopped, every vehicle is where the
// in-process reference has it (summary.json prints 6 digits).
TEST(Robustness, LockstepWithLossAndReorderingReproducesTheFaultFreeRun) {
  const std::string dir = scratch_dir("robust_lockstep_faults");
  Swarm swarm(dir, 151, scenario("paper_delta.yaml"));
  const std::string faults = "delay=1,jitter=2,drop=0.2";
  swarm.start_sim({"--clock", "lockstep", "--transport", "udp", "--faults", faults + ",seed=1", "--retransmit", "0.005",
                   "--min-state-readers", "4", "--duration", "150", "--stats", dir + "/sim_stats.json"});
  for (int id : {1, 2, 3}) swarm.start_agent(id, {"--transport", "udp", "--faults", faults + ",seed=" + std::to_string(10 + id)});
  swarm.start_recorder(dir + "/run", {"--transport", "udp", "--until-settled", "--duration", "150", "--quiet"});
  ASSERT_EQ(swarm.recorder->wait(240.0), 0) << read_text(dir + "/ground_station.log");
  swarm.sim->stop();
  const auto s = read_json(dir + "/run/summary.json");
  EXPECT_TRUE(s["settled"].get<bool>());
  EXPECT_EQ(s["collisions"].get<int>(), 0);
  EXPECT_LT(s["max_pair_error_m"].get<double>(), 0.05);
  // The faults were really on: the simulator had to resend states. The
  // recorder (also behind the simulator's faulted sender) is part of the
  // lockstep handshake, so the resends gave it every tick too.
  const auto stats = read_json(dir + "/sim_stats.json");
  EXPECT_GT(stats["retransmissions"].get<int>(), 1000);
  EXPECT_EQ(s["state_ticks_missed"].get<int>(), 0);
  EXPECT_TRUE(s["complete"].get<bool>());

  const Scenario sc = load_scenario(scenario("paper_delta.yaml"));
  InProcessOptions opt;
  opt.duration_s = s["end_time_s"].get<double>() + 0.005;
  opt.record_every_ticks = 1;
  const RunResult ref = run_in_process(sc, opt);
  ASSERT_FALSE(ref.samples.empty());
  const RunSample* at = nullptr;
  for (const auto& sample : ref.samples)
    if (std::abs(sample.time - s["end_time_s"].get<double>()) < 1e-6) at = &sample;
  ASSERT_NE(at, nullptr) << "no reference sample at t = " << s["end_time_s"];
  for (const auto& v : at->vehicles) {
    const auto& p = s["final_positions"][std::to_string(v.id)];
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(p[k].get<double>(), v.state.position[k], 2e-5) << "vehicle " << v.id;
  }
}

// Realtime, the case: 50 ms one-way delay and 20 % loss on the states
// (sim_world) and on every agent's commands. paper_delta settles at ~66 s of
// simulated time fault-free; with these faults it settled at 56.8 s in the
// measurement of docs/robustness.md. Realtime factor 1 (the agents' 100 Hz
// and the 50 ms are wall time: a faster clock would change both), so this
// test takes ~60-90 s.
TEST(Robustness, RealtimeWith50msDelayAnd20PercentLossConvergesWithoutCollision) {
  const std::string dir = scratch_dir("robust_realtime_faults");
  Swarm swarm(dir, 152, scenario("paper_delta.yaml"));
  swarm.start_sim({"--clock", "realtime", "--transport", "udp", "--faults", "delay=50,drop=0.2,seed=1",
                   "--min-state-readers", "4", "--duration", "100", "--stats", dir + "/sim_stats.json"});
  for (int id : {1, 2, 3})
    swarm.start_agent(id, {"--transport", "udp", "--faults", "delay=50,drop=0.2,seed=" + std::to_string(1 + id)});
  swarm.start_recorder(dir + "/run", {"--transport", "udp", "--until-settled", "--duration", "95", "--quiet"});
  const int rc = swarm.recorder->wait(150.0);
  swarm.sim->signal(SIGTERM);
  ASSERT_EQ(swarm.sim->wait(20.0), 0) << read_text(dir + "/sim_world.log");
  ASSERT_EQ(rc, 0) << "not settled by t = 95 s: " << read_text(dir + "/run/summary.json");
  const auto s = read_json(dir + "/run/summary.json");
  EXPECT_TRUE(s["settled"].get<bool>());
  EXPECT_LT(s["max_pair_error_m"].get<double>(), 0.05);
  EXPECT_LT(s["goal_error_m"].get<double>(), 0.05);
  EXPECT_EQ(s["collisions"].get<int>(), 0);
  // (No assertion on failsafe events: 20 % loss alone starves a vehicle of
  // commands for 0.5 s with probability 0.2^50, but a machine shared with other
  // work can stall a process that long; the count is printed.)
  EXPECT_GT(s["min_pair_separation_m"].get<double>(), 0.5);
  // The recorder reads the reliable state batches (idl/swarm.idl,
  // kTopicStateBatch): 20 % of their datagrams are dropped too, and repaired,
  // so it has every tick (the agents' best-effort stream loses ~20 %).
  EXPECT_EQ(s["state_ticks_missed"].get<int>(), 0);
  EXPECT_TRUE(s["complete"].get<bool>());
  const auto stats = read_json(dir + "/sim_stats.json");
  // Sense-to-actuate includes both 50 ms delays.
  EXPECT_GT(stats["latency_ms"]["p50"].get<double>(), 100.0);
  EXPECT_LT(stats["latency_ms"]["p50"].get<double>(), 150.0);
  const double wall = stats["wall_time_s"].get<double>();
  for (const auto& [id, count] : stats["commands_received"].items()) {
    // Agents cycle as states arrive (--sync state): ~80 % of the 100 Hz states
    // arrive, the watchdog fills some gaps, then 20 % of the commands are
    // dropped: about 0.8 x (0.8..1.0) of 100 Hz.
    EXPECT_GT(count.get<double>() / (100.0 * wall), 0.55) << "vehicle " << id;
    EXPECT_LT(count.get<double>() / (100.0 * wall), 0.85) << "vehicle " << id;
  }
  std::printf("[ measured ] settled at t=%.2f s (settle time 0.05 m: %.2f s), final max pair error %.4f m, goal error "
              "%.4f m, min separation %.3f m, failsafe events %d; latency p50 %.1f ms p99 %.1f ms; states recorded %d\n",
              s["settled_at_s"].get<double>(),
              s["settle_time_0.05_s"].is_null() ? std::nan("") : s["settle_time_0.05_s"].get<double>(),  // null: never within
              s["max_pair_error_m"].get<double>(),
              s["goal_error_m"].get<double>(), s["min_pair_separation_m"].get<double>(), s["failsafe_events"].get<int>(),
              stats["latency_ms"]["p50"].get<double>(), stats["latency_ms"]["p99"].get<double>(),
              s["state_samples"].get<int>());
}

// ---------------------------------------------------------------- kill -9 of an agent

// Realtime swarm; agent 2 is killed with SIGKILL at t ~ 15 s and restarted 5 s
// later. Its vehicle must enter failsafe one command timeout (0.5 s) after
// its last command; agents 1 and 3 keep flying, count 2 as a lost neighbour
// (its state says failsafe) and keep avoiding it; nobody collides; the
// restarted agent takes its vehicle out of failsafe and the formation
// recovers (max pair error < 0.1 m again).
TEST(Robustness, KilledAgentsVehicleFailsafesOthersFlyOnRestartedAgentRejoins) {
  const std::string dir = scratch_dir("robust_kill_agent");
  const std::string run = dir + "/run";
  Swarm swarm(dir, 153, scenario("paper_delta.yaml"));
  swarm.start_sim({"--clock", "realtime", "--min-state-readers", "4", "--duration", "150"});
  for (int id : {1, 2, 3}) swarm.start_agent(id);
  swarm.start_recorder(run, {"--quiet"});
  ASSERT_TRUE(wait_for_sim_time(run, 15.0, 60.0)) << read_text(dir + "/sim_world.log");

  Process& agent2 = *swarm.agents[1];
  agent2.signal(SIGKILL);
  const auto killed = Clock::now();
  ASSERT_EQ(agent2.wait(5.0), 128 + SIGKILL);
  double t_enter = -1;
  ASSERT_TRUE(eventually(5.0, [&] {
    const auto events = read_events(run);
    const Event* e = find_event(events, "failsafe_enter", 2);
    if (e) t_enter = e->t;
    return e != nullptr;
  })) << "vehicle 2 never entered failsafe";
  const double enter_wall_s = wall_since(killed);
  EXPECT_LT(enter_wall_s, 1.5) << "the recorder saw the failsafe late (command timeout 0.5 s)";

  // Agents 1 and 3 fly on while 2 is down.
  std::this_thread::sleep_for(std::chrono::seconds(5));
  EXPECT_TRUE(swarm.agents[0]->running());
  EXPECT_TRUE(swarm.agents[2]->running());

  swarm.start_agent(2, {}, "_restarted");
  const auto restarted = Clock::now();
  double t_exit = -1;
  // 30 s: a new process's start and discovery, which on a loaded machine (or
  // under ThreadSanitizer) took over 15 s; the time it did take is printed.
  ASSERT_TRUE(eventually(30.0, [&] {
    const auto events = read_events(run);
    const Event* e = find_event(events, "failsafe_exit", 2, t_enter);
    if (e) t_exit = e->t;
    return e != nullptr;
  })) << "the restarted agent never took vehicle 2 out of failsafe: " << read_text(dir + "/agent_2_restarted.log");
  const double rejoin_wall_s = wall_since(restarted);

  // Recovery: max pair error below 0.1 m for 3 s of simulated time after the rejoin.
  double t_recovered = -1;
  const bool recovered = eventually(90.0, [&] {
    const Csv errors = read_csv(run + "/errors.csv");
    const int max_col = column(errors, "max_error");
    double below_since = -1;
    for (const auto& r : errors.rows) {
      if (static_cast<int>(r.size()) <= max_col) continue;
      const double t = std::atof(r[0].c_str());
      if (t < t_exit) continue;
      if (std::atof(r[max_col].c_str()) < 0.1) {
        if (below_since < 0) below_since = t;
        if (t - below_since >= 3.0) {
          t_recovered = below_since;
          return true;
        }
      } else {
        below_since = -1;
      }
    }
    return false;
  }, 0.5);
  swarm.recorder->signal(SIGTERM);
  ASSERT_EQ(swarm.recorder->wait(20.0), 0);
  ASSERT_TRUE(recovered) << "the formation did not recover after the rejoin";

  // Failsafe latency: from the last command agent 2 computed (its last status
  // before the kill) to the failsafe, in simulated time.
  const Csv status = read_csv(run + "/status.csv");
  const int lost_col = column(status, "neighbours_lost");
  ASSERT_GE(lost_col, 0);
  double last_status_2 = -1;
  int outage_rows = 0, outage_rows_counting_2_lost = 0;
  for (const auto& r : status.rows) {
    const double t = std::atof(r[0].c_str());
    const int id = std::atoi(r[1].c_str());
    if (id == 2 && t < t_enter) last_status_2 = std::max(last_status_2, t);
    if ((id == 1 || id == 3) && t > t_enter + 0.05 && t < t_exit - 0.05) {
      ++outage_rows;
      outage_rows_counting_2_lost += std::atoi(r[lost_col].c_str()) >= 1;
    }
  }
  ASSERT_GT(last_status_2, 0);
  const double failsafe_latency = t_enter - last_status_2;
  EXPECT_GE(failsafe_latency, 0.5 - 1e-6);
  EXPECT_LE(failsafe_latency, 0.5 + 0.1) << "command timeout 0.5 s + margin";
  EXPECT_GT(outage_rows, 300);
  // All of them, unless the machine stalled an agent's input past its timeout
  // (its hold status then reports no neighbours): allow 5 %.
  EXPECT_GE(outage_rows_counting_2_lost, 0.95 * outage_rows) << "agents 1 and 3 must count 2 as lost while it is in failsafe";

  // The rest of the formation holds: pair 1-3 stays near its 2 m while 2 is down.
  const Csv errors = read_csv(run + "/errors.csv");
  const int e13 = column(errors, "e_1_3");
  double worst_13 = 0;
  for (const auto& r : errors.rows) {
    const double t = std::atof(r[0].c_str());
    if (t > t_enter && t < t_exit) worst_13 = std::max(worst_13, std::abs(std::atof(r[e13].c_str())));
  }
  EXPECT_LT(worst_13, 0.35);

  // Nobody collided, 1 and 3 kept their commands flowing, and every process is alive.
  const auto events = read_events(run);
  EXPECT_EQ(count_kind(events, "collision"), 0);
  const int others_failsafe = count_kind(events, "failsafe_enter") - 1;
  const auto s = read_json(run + "/summary.json");
  EXPECT_EQ(s["collisions"].get<int>(), 0);
  EXPECT_GT(s["min_pair_separation_m"].get<double>(), 0.3);
  EXPECT_TRUE(swarm.sim->running());
  EXPECT_TRUE(swarm.agents[0]->running());
  EXPECT_TRUE(swarm.agents[2]->running());
  EXPECT_TRUE(swarm.agents[3]->running());
  std::printf("[ measured ] kill at t~%.2f s; failsafe %.3f s (sim) after the last command, seen %.2f s (wall) after "
              "the kill; restart -> failsafe exit %.2f s (wall), t_exit %.2f s; recovered (max error < 0.1 m) at "
              "t=%.2f s, %.2f s after the rejoin; worst |e_1_3| during the outage %.3f m; min separation %.3f m; "
              "other failsafe events (machine stalls) %d\n",
              last_status_2, failsafe_latency, enter_wall_s, rejoin_wall_s, t_exit, t_recovered, t_recovered - t_exit,
              worst_13, s["min_pair_separation_m"].get<double>(), others_failsafe);
}

// ---------------------------------------------------------------- ground station kill -9

// The recorder is killed with SIGKILL between two flushes; what it had flushed
// is on disk in complete lines. A second recorder started later adopts the
// running mission and records into a new run directory, while the swarm flew
// on without any recorder.
TEST(Robustness, KilledGroundStationLosesNoFlushedLineAndANewOneAdoptsTheMission) {
  const std::string dir = scratch_dir("robust_kill_gs");
  Swarm swarm(dir, 154, scenario("paper_delta.yaml"));
  swarm.start_sim({"--clock", "realtime", "--min-state-readers", "4", "--duration", "60", "--stats", dir + "/sim_stats.json"});
  for (int id : {1, 2, 3}) swarm.start_agent(id);
  swarm.start_recorder(dir + "/run1", {"--quiet"}, "ground_station_1.log");
  ASSERT_TRUE(wait_for_sim_time(dir + "/run1", 6.0, 60.0)) << read_text(dir + "/sim_world.log");
  std::this_thread::sleep_for(std::chrono::milliseconds(370));  // somewhere between two flushes
  swarm.recorder->signal(SIGKILL);
  ASSERT_EQ(swarm.recorder->wait(5.0), 128 + SIGKILL);

  // What the killed recorder left: summary.partial.json is rewritten after
  // each flush, so it tells how many states had been flushed by then.
  const auto partial = read_json(dir + "/run1/summary.partial.json");
  const std::size_t flushed_states = partial["state_samples"].get<std::size_t>();
  const double flushed_until = partial["end_time_s"].get<double>();
  // Every newline-terminated line is a whole row, and every row flushed is
  // there. (That the file does not end in a torn fragment written after the
  // last flush is KilledGroundStationLeavesNoTornLine's.)
  const Csv states = read_csv(dir + "/run1/states.csv");
  ASSERT_EQ(states.header.size(), 12u);
  EXPECT_EQ(states.bad_rows, 0u) << "states.csv has lines without the header's 12 columns";
  EXPECT_GE(states.rows.size(), 3 * flushed_states) << "flushed state lines are missing";
  ASSERT_FALSE(states.rows.empty());
  const double last_t1 = std::atof(states.rows.back()[0].c_str());
  EXPECT_GE(last_t1 + 1e-9, flushed_until);
  for (const char* f : {"errors.csv", "status.csv", "events.csv", "mission.csv"})
    EXPECT_EQ(read_csv(dir + "/run1/" + f).bad_rows, 0u) << f;
  EXPECT_GE(read_csv(dir + "/run1/errors.csv").rows.size(), flushed_states);
  EXPECT_GE(read_csv(dir + "/run1/mission.csv").rows.size(), 2u) << "the formation and goal lines (flushed at once)";

  // The swarm flies on without a recorder, then a new one joins.
  std::this_thread::sleep_for(std::chrono::seconds(2));
  EXPECT_TRUE(swarm.sim->running());
  swarm.start_recorder(dir + "/run2", {"--publish-mission", "auto", "--duration", "25", "--quiet"}, "ground_station_2.log");
  ASSERT_EQ(swarm.recorder->wait(60.0), 0) << read_text(dir + "/ground_station_2.log");
  const Csv states2 = read_csv(dir + "/run2/states.csv");
  ASSERT_FALSE(states2.rows.empty());
  EXPECT_GT(std::atof(states2.rows.front()[0].c_str()), last_t1 + 1.0) << "the second recorder started later";
  const Csv mission2 = read_csv(dir + "/run2/mission.csv");
  // Adopted, not published again: a recorder that publishes the scenario's
  // mission over a running one writes revision 2 (ground_station_node.cpp).
  bool formation_rev1 = false, goal_rev1 = false, other_revision = false;
  for (const auto& r : mission2.rows) {
    formation_rev1 |= r.size() > 2 && r[1] == "formation" && r[2] == "1";
    goal_rev1 |= r.size() > 2 && r[1] == "goal" && r[2] == "1";
    other_revision |= r.size() > 2 && r[2] != "1";
  }
  EXPECT_TRUE(formation_rev1 && goal_rev1) << read_text(dir + "/run2/mission.csv");
  EXPECT_FALSE(other_revision) << read_text(dir + "/run2/mission.csv");
  const auto s2 = read_json(dir + "/run2/summary.json");
  EXPECT_EQ(s2["collisions"].get<int>(), 0);
  EXPECT_GT(s2["state_samples"].get<int>(), 1000);

  // The swarm never noticed: every vehicle's commands kept flowing (a gap of
  // the kill-to-restart length, 2 s and more, would cost 8 %).
  swarm.sim->signal(SIGTERM);
  ASSERT_EQ(swarm.sim->wait(20.0), 0);
  for (auto& a : swarm.agents) EXPECT_TRUE(a->running());
  // Compared with what the processes actually did, not with 100 Hz x wall
  // time: every state the simulator published was answered by a command or
  // is counted by the agent as an overrun (its cumulative count in the second
  // run's status.csv). Under a CPU hog an agent skips states it got too late
  // (measured: 2165 commands + 430 overruns for 2593 states; a wall-time bound
  // of 0.9 x 100 Hz failed with 2188 vs 2263), while the 2 s and more of a
  // stalled swarm between the two recorders would cost 8 %.
  const auto stats = read_json(dir + "/sim_stats.json");
  const double published = stats["states_published"].get<double>();
  std::map<std::string, double> overruns;
  const Csv status2 = read_csv(dir + "/run2/status.csv");
  const int id_col = column(status2, "id"), overruns_col = column(status2, "overruns");
  ASSERT_GE(overruns_col, 0);
  for (const auto& r : status2.rows)
    if (static_cast<int>(r.size()) > overruns_col) overruns[r[id_col]] = std::atof(r[overruns_col].c_str());
  for (const auto& [id, count] : stats["commands_received"].items())
    EXPECT_GT(count.get<double>() + overruns[id], 0.93 * published)
        << "vehicle " << id << ": " << count << " commands + " << overruns[id] << " overruns of " << published << " states";
  std::printf("[ measured ] killed recorder: %zu complete state lines on disk, %zu flushed per summary.partial.json "
              "(t <= %.2f s); last line t=%.2f s; second recorder from t=%.2f s\n",
              states.rows.size(), 3 * flushed_states, flushed_until, last_t1, std::atof(states2.rows.front()[0].c_str()));
}

// The issue: "the killed one's files are complete up to its last flush". The
// recorder used to write its CSVs through std::ofstream, whose 8 KiB buffer
// also spills to disk whenever it fills, at any byte: after SIGKILL the file
// ended in a torn line a CSV reader rejects (this test failed on every run:
// e.g. states.csv ending in "50.54,2,-2.8,1.5"). ground_station/recorder.cpp
// now buffers whole lines and writes them at flush; this is the regression
// test. A flooding lockstep simulator (no agents: it never waits) writes
// ~10 kHz of lines, so a torn line would be near certain within 2 s.
TEST(Robustness, KilledGroundStationLeavesNoTornLine) {
  const std::string dir = scratch_dir("robust_gs_torn_line");
  Swarm swarm(dir, 157, scenario("paper_delta.yaml"));
  swarm.start_recorder(dir + "/run", {"--quiet"});
  swarm.start_sim({"--clock", "lockstep", "--start-timeout", "1", "--min-state-readers", "1", "--duration", "0"});
  ASSERT_TRUE(wait_for_sim_time(dir + "/run", 5.0, 30.0)) << read_text(dir + "/sim_world.log");
  std::this_thread::sleep_for(std::chrono::milliseconds(530));
  swarm.recorder->signal(SIGKILL);
  ASSERT_EQ(swarm.recorder->wait(5.0), 128 + SIGKILL);
  for (const char* f : {"states.csv", "errors.csv"}) {
    const Csv c = read_csv(dir + "/run/" + f);
    EXPECT_EQ(c.bad_rows, 0u) << f;
    EXPECT_TRUE(c.ends_with_newline) << f << " ends in a torn line (written after the last flush, cut by the kill): "
                                     << read_text(dir + "/run/" + f).substr(read_text(dir + "/run/" + f).rfind('\n') + 1);
  }
}

// ---------------------------------------------------------------- sim_world restart

// Realtime: sim_world is killed with SIGKILL while the agents run. The agents
// see the states go stale, stop commanding (hold), and when a new sim_world
// starts they see its new world epoch and command its vehicles again.
TEST(Robustness, AgentsHoldWhileTheSimulatorIsGoneAndFollowTheRestartedOne) {
  const std::string dir = scratch_dir("robust_sim_restart");
  Swarm swarm(dir, 155, scenario("paper_delta.yaml"));
  swarm.start_sim({"--clock", "realtime", "--min-state-readers", "3", "--duration", "0"}, "sim_world_1.log");
  for (int id : {1, 2, 3}) swarm.start_agent(id);
  // The progress line at t = 10 s: every vehicle flown by its agent.
  ASSERT_TRUE(wait_for_text(dir + "/sim_world_1.log", "vehicles active 3", 60.0)) << read_text(dir + "/sim_world_1.log");
  swarm.sim->signal(SIGKILL);
  ASSERT_EQ(swarm.sim->wait(5.0), 128 + SIGKILL);
  for (int id : {1, 2, 3})
    EXPECT_TRUE(wait_for_text(dir + "/agent_" + std::to_string(id) + ".log", "not commanding", 5.0)) << "agent " << id;
  std::this_thread::sleep_for(std::chrono::seconds(2));

  swarm.start_sim({"--clock", "realtime", "--min-state-readers", "3", "--duration", "8", "--stats", dir + "/sim_stats_2.json"},
                  "sim_world_2.log");
  ASSERT_EQ(swarm.sim->wait(60.0), 0) << read_text(dir + "/sim_world_2.log");
  const auto stats = read_json(dir + "/sim_stats_2.json");
  const double published = stats["states_published"].get<double>();  // not 100 Hz x wall: see above
  for (const auto& [id, count] : stats["commands_received"].items()) {
    EXPECT_GT(count.get<double>(), 0.0) << "vehicle " << id;
    EXPECT_GT(count.get<double>(), 0.8 * published) << "vehicle " << id << ": agents must resume at once";
  }
  for (int id : {1, 2, 3}) {
    const std::string log = read_text(dir + "/agent_" + std::to_string(id) + ".log");
    EXPECT_NE(log.find("simulator restarted"), std::string::npos) << log;
    EXPECT_NE(log.find("resuming control"), std::string::npos) << log;
    EXPECT_TRUE(swarm.agents[static_cast<std::size_t>(id - 1)]->running()) << "agent " << id << " died";
  }
  EXPECT_EQ(read_text(dir + "/sim_world_2.log").find("entered failsafe"), std::string::npos)
      << read_text(dir + "/sim_world_2.log");
}

// Lockstep: the restarted simulator's ticks are answered from tick 0 (the
// agents reset their tick bookkeeping on the new world epoch), so it runs to
// its end with every command of every tick.
TEST(Robustness, LockstepAgentsFollowARestartedSimulatorFromTickZero) {
  const std::string dir = scratch_dir("robust_sim_restart_lockstep");
  Swarm swarm(dir, 156, scenario("paper_delta.yaml"));
  swarm.start_sim({"--clock", "lockstep", "--min-state-readers", "3", "--duration", "0"}, "sim_world_1.log");
  for (int id : {1, 2, 3}) swarm.start_agent(id);
  ASSERT_TRUE(wait_for_text(dir + "/sim_world_1.log", "t=  10.00", 60.0)) << read_text(dir + "/sim_world_1.log");
  swarm.sim->signal(SIGKILL);
  ASSERT_EQ(swarm.sim->wait(5.0), 128 + SIGKILL);
  std::this_thread::sleep_for(std::chrono::seconds(1));
  swarm.start_sim({"--clock", "lockstep", "--min-state-readers", "3", "--duration", "5", "--stats", dir + "/sim_stats_2.json"},
                  "sim_world_2.log");
  ASSERT_EQ(swarm.sim->wait(60.0), 0) << read_text(dir + "/sim_world_2.log");
  const auto stats = read_json(dir + "/sim_stats_2.json");
  EXPECT_EQ(stats["states_published"].get<int>(), 501);
  for (const auto& [id, count] : stats["commands_received"].items())
    EXPECT_GE(count.get<int>(), 500) << "vehicle " << id << ": one answer per tick";
  for (int id : {1, 2, 3}) {
    EXPECT_NE(read_text(dir + "/agent_" + std::to_string(id) + ".log").find("simulator restarted"), std::string::npos);
    EXPECT_TRUE(swarm.agents[static_cast<std::size_t>(id - 1)]->running());
  }
}

// ---------------------------------------------------------------- lockstep agent lost / joined

// An agent that stops answering (SIGSTOP: its liveliness lease of 1 s has not
// run out when the 0.3 s answer timeout does) is declared lost and the swarm
// goes on without it; when it answers again it has joined. Both are events
// (swarm/events -> events.csv), not only log lines. Under a CPU hog another
// agent may miss the 0.3 s too: that loss is real and allowed, but it must end
// in a rejoin like agent 2's. Domain 180.
TEST(Robustness, LockstepLostAndRejoinedAgentArePublishedEvents) {
  const std::string dir = scratch_dir("robust_agent_lost_event");
  Swarm swarm(dir, 180, scenario("paper_delta.yaml"));
  swarm.start_sim({"--clock", "lockstep", "--min-state-readers", "4", "--duration", "0", "--answer-timeout", "0.3"});
  for (int id : {1, 2, 3}) swarm.start_agent(id);
  swarm.start_recorder(dir + "/run", {"--quiet"});
  ASSERT_TRUE(wait_for_sim_time(dir + "/run", 2.0, 60.0)) << read_text(dir + "/sim_world.log");
  const double stopped_at = last_state_time(dir + "/run");
  swarm.agents[1]->signal(SIGSTOP);
  // A copy: find_event points into the vector it searched.
  const auto lost_after_stop = [&]() -> std::optional<Event> {
    const auto events = read_events(dir + "/run");
    const Event* e = find_event(events, "agent_lost", 2, stopped_at - 0.5);
    return e ? std::optional<Event>(*e) : std::nullopt;
  };
  EXPECT_TRUE(eventually(20.0, [&] { return lost_after_stop().has_value(); })) << read_text(dir + "/run/events.csv");
  const double lost_at = last_state_time(dir + "/run");
  // The others fly on without it.
  EXPECT_TRUE(wait_for_sim_time(dir + "/run", lost_at + 1.0, 30.0));
  swarm.agents[1]->signal(SIGCONT);
  const auto lost = lost_after_stop();
  ASSERT_TRUE(lost.has_value());
  const double lost_t = lost->t;
  EXPECT_TRUE(eventually(20.0, [&] { return find_event(read_events(dir + "/run"), "agent_joined", 2, lost_t) != nullptr; }))
      << read_text(dir + "/run/events.csv");
  // Every other agent's last word is a join (or it was never lost), allowing
  // a loss just before this look the time to end.
  const auto last_word = [&](int id) {
    std::string last;
    for (const auto& e : read_events(dir + "/run"))
      if (e.vehicle == id && (e.kind == "agent_lost" || e.kind == "agent_joined")) last = e.kind;
    return last;
  };
  EXPECT_TRUE(eventually(20.0, [&] { return last_word(1) != "agent_lost" && last_word(3) != "agent_lost"; }))
      << "an agent was lost and never rejoined\n" << read_text(dir + "/run/events.csv");
}

}  // namespace
}  // namespace swarm::test
