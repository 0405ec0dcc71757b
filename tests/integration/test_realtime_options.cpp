// --rt-priority, --cpu and --lock-memory (process/realtime.hpp): what the
// kernel reports for every thread of the running processes, not what the
// process says it did. Multi-process tier, DDS domains 125-128.
#include <gtest/gtest.h>

#include <sched.h>

#include <csignal>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "process/process_support.hpp"
#include "process/realtime.hpp"
#include "process_harness.hpp"

namespace swarm::test {
namespace {

using process::parse_cpu_list;

TEST(RealtimeOptions, CpuListsAreParsedStrictly) {
  EXPECT_EQ(parse_cpu_list("1", "--cpu"), (std::vector<int>{1}));
  EXPECT_EQ(parse_cpu_list("3,0-1,1", "--cpu"), (std::vector<int>{0, 1, 3}));
  for (const char* bad : {"", ",", "1,", "a", "1-", "-1", "2-1", "0x1", "1024", "1 2"}) {
    try {
      parse_cpu_list(bad, "--cpu");
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const process::UsageError& e) {
      EXPECT_NE(std::string(e.what()).find("--cpu"), std::string::npos) << e.what();
    }
  }
}

// Fields 40 (rt_priority) and 41 (policy) of /proc/PID/task/TID/stat; the
// command name (field 2) may hold spaces, so count from its closing ')'.
std::pair<int, int> priority_and_policy(const std::filesystem::path& stat) {
  std::string text = read_text(stat.string());
  std::istringstream rest(text.substr(text.rfind(')') + 2));
  std::string field;
  int priority = -1, policy = -1;
  for (int n = 3; rest >> field; ++n) {
    if (n == 40) priority = std::stoi(field);
    if (n == 41) policy = std::stoi(field);
  }
  return {priority, policy};
}

std::string status_field(pid_t pid, const std::string& key) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind(key + ":", 0) == 0) {
      const auto v = line.find_first_not_of(" \t", key.size() + 1);
      return v == std::string::npos ? "" : line.substr(v);
    }
  return "";
}

bool may_use_fifo() {
  sched_param p{};
  p.sched_priority = 1;
  if (::sched_setscheduler(0, SCHED_FIFO, &p) != 0) return false;
  p.sched_priority = 0;
  ::sched_setscheduler(0, SCHED_OTHER, &p);
  return true;
}

// The sanitizer runtimes replace mlockall with a no-op (they reserve terabytes
// of shadow address space), so a sanitizer build (deploy/sanitize.sh) of the
// executables locks nothing and VmLck stays 0 there.
#if defined(__SANITIZE_THREAD__) || defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitizerBuild = true;
#else
constexpr bool kSanitizerBuild = false;
#endif

TEST(RealtimeOptions, EveryThreadOfAFlyingSwarmRunsUnderTheAskedPolicyAndCpus) {
  if (!may_use_fifo()) GTEST_SKIP() << "this test process may not use SCHED_FIFO (needs root or CAP_SYS_NICE)";
  const std::string dir = scratch_dir("realtime_options");
  Swarm swarm(dir, 125, SWARM_SOURCE_DIR "/deploy/scenarios/paper_delta.yaml");
  const std::vector<std::string> rt{"--rt-priority", "7", "--cpu", "0", "--lock-memory"};
  auto with = [&](std::vector<std::string> a) {
    a.insert(a.end(), rt.begin(), rt.end());
    return a;
  };
  swarm.start_sim(with({"--clock", "realtime", "--duration", "60", "--stats", dir + "/sim_stats.json"}));
  for (int id : {1, 2, 3}) swarm.start_agent(id, with({}));
  // Flying: the simulator saw all three agents' commands (its participant and
  // every Fast DDS thread exist by then).
  ASSERT_TRUE(wait_for_text(dir + "/sim_world.log", "agents matched", 60.0)) << read_text(dir + "/sim_world.log");
  std::vector<pid_t> pids{swarm.sim->pid()};
  for (auto& a : swarm.agents) pids.push_back(a->pid());
  for (pid_t pid : pids) {
    int threads = 0;
    for (const auto& task : std::filesystem::directory_iterator("/proc/" + std::to_string(pid) + "/task")) {
      const auto [priority, policy] = priority_and_policy(task.path() / "stat");
      EXPECT_EQ(policy, SCHED_FIFO) << task.path();
      EXPECT_EQ(priority, 7) << task.path();
      ++threads;
    }
    EXPECT_GT(threads, 3) << "pid " << pid << ": Fast DDS starts its own threads; they must inherit the policy";
    EXPECT_EQ(status_field(pid, "Cpus_allowed_list"), "0") << "pid " << pid;
    const std::string locked = status_field(pid, "VmLck");  // "1234 kB"
    if (!kSanitizerBuild) {
      EXPECT_GT(std::atol(locked.c_str()), 0) << "pid " << pid << " VmLck " << locked;
    }
  }
  for (auto& a : swarm.agents) EXPECT_TRUE(a->running());
  EXPECT_TRUE(swarm.sim->running());
}

// The processes of this host whose command line holds every one of `words`.
std::vector<pid_t> processes_with(const std::vector<std::string>& words) {
  std::vector<pid_t> found;
  for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::string cmdline = read_text(entry.path().string() + "/cmdline");
    for (char& c : cmdline)
      if (c == '\0') c = ' ';
    bool all = !cmdline.empty();
    for (const auto& w : words) all = all && cmdline.find(w) != std::string::npos;
    if (all) found.push_back(static_cast<pid_t>(std::stoi(name)));
  }
  return found;
}

// deploy/run_swarm.sh --rt-priority N: sim_world and the agents at N, every
// thread; the recorder left SCHED_OTHER.
TEST(RealtimeOptions, LauncherRunsSimulatorAndAgentsUnderFifoAndTheRecorderNot) {
  if (!may_use_fifo()) GTEST_SKIP() << "this test process may not use SCHED_FIFO (needs root or CAP_SYS_NICE)";
  const std::string dir = scratch_dir("launcher_rt_priority");
  Process launcher({"/bin/bash", source_dir() + "/deploy/run_swarm.sh", scenario("paper_delta.yaml"), "--clock", "realtime",
                    "--duration", "60", "--rt-priority", "6", "--domain", "128", "--run-dir", dir + "/run",
                    "--build-dir", build_dir(), "--quiet"},
                   dir + "/launcher.log");
  ASSERT_TRUE(wait_for_text(dir + "/run/sim_world.log", "agents matched", 60.0)) << read_text(dir + "/launcher.log");
  const std::string run_dir = dir + "/run";
  const auto policy_of = [](pid_t pid) {
    std::set<std::pair<int, int>> seen;
    for (const auto& task : std::filesystem::directory_iterator("/proc/" + std::to_string(pid) + "/task"))
      seen.insert(priority_and_policy(task.path() / "stat"));
    return seen;
  };
  const auto sims = processes_with({"sim_world/sim_world", run_dir});
  const auto agents = processes_with({"agents/agent", "--domain 128"});
  const auto recorders = processes_with({"ground_station/ground_station", run_dir});
  ASSERT_EQ(sims.size(), 1u);
  ASSERT_EQ(agents.size(), 3u);
  ASSERT_EQ(recorders.size(), 1u);
  EXPECT_EQ(policy_of(sims[0]), (std::set<std::pair<int, int>>{{6, SCHED_FIFO}})) << "sim_world, every thread";
  for (pid_t a : agents) EXPECT_EQ(policy_of(a), (std::set<std::pair<int, int>>{{6, SCHED_FIFO}})) << "agent " << a;
  EXPECT_EQ(policy_of(recorders[0]), (std::set<std::pair<int, int>>{{0, SCHED_OTHER}})) << "the recorder";
  launcher.signal(SIGINT);
  EXPECT_EQ(launcher.wait(30.0), 130) << read_text(dir + "/launcher.log");
}

TEST(RealtimeOptions, RefusedPriorityIsOneLineAndExitOne) {
  // An unprivileged user with no rtprio limit: the kernel refuses SCHED_FIFO.
  if (::geteuid() != 0) GTEST_SKIP() << "needs root to run the executable as user nobody";
  const std::string dir = scratch_dir("realtime_refused");
  std::filesystem::permissions(dir, std::filesystem::perms::all);
  Process p({"/usr/bin/setpriv", "--reuid=nobody", "--regid=nogroup", "--clear-groups", "--inh-caps=-all",
             exe("sim_world/sim_world"), SWARM_SOURCE_DIR "/deploy/scenarios/paper_delta.yaml", "--domain", "126",
             "--rt-priority", "10", "--duration", "1"},
            dir + "/sim_world.log");
  EXPECT_EQ(p.wait(30.0), 1);
  const std::string log = read_text(dir + "/sim_world.log");
  EXPECT_NE(log.find("--rt-priority 10: SCHED_FIFO refused"), std::string::npos) << log;
  EXPECT_NE(log.find("CAP_SYS_NICE"), std::string::npos) << log;
}

TEST(RealtimeOptions, CpuThisMachineDoesNotHaveIsRefused) {
  const std::string dir = scratch_dir("realtime_bad_cpu");
  Process p({exe("sim_world/sim_world"), SWARM_SOURCE_DIR "/deploy/scenarios/paper_delta.yaml", "--domain", "127",
             "--cpu", "1023", "--duration", "1"},
            dir + "/sim_world.log");
  EXPECT_EQ(p.wait(30.0), 1);
  EXPECT_NE(read_text(dir + "/sim_world.log").find("--cpu 1023: sched_setaffinity refused"), std::string::npos)
      << read_text(dir + "/sim_world.log");
  Process q({exe("agents/agent"), SWARM_SOURCE_DIR "/deploy/scenarios/paper_delta.yaml", "--id", "1", "--domain",
             "127", "--cpu", "0-"},
            dir + "/agent.log");
  EXPECT_EQ(q.wait(30.0), 2);
  EXPECT_NE(read_text(dir + "/agent.log").find("--cpu '0-'"), std::string::npos) << read_text(dir + "/agent.log");
}

}  // namespace
}  // namespace swarm::test
