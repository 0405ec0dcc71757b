// Bad input as a new user types it (issue: review findings): each gives one
// clear line and a non-zero exit, never a hang. Assertions are on exit codes
// and on the one thing the message must name; DDS domains 176-183.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/mission.hpp"
#include "core/scenario.hpp"
#include "ground_station/mission_client.hpp"
#include "process/process_support.hpp"
#include "process_harness.hpp"

namespace swarm::test {
namespace {

std::string ground_station() { return exe("ground_station/ground_station"); }
std::string run_swarm() { return source_dir() + "/deploy/run_swarm.sh"; }

// Runs argv to its end (at most timeout_s) and returns its exit code and output.
std::pair<int, std::string> run(const std::vector<std::string>& argv, const std::string& dir, const std::string& name,
                                double timeout_s = 30.0) {
  const std::string log = dir + "/" + name + ".log";
  Process p(argv, log);
  const int code = p.wait(timeout_s);
  return {code, read_text(log)};
}

bool contains(const std::string& text, const std::string& needle) { return text.find(needle) != std::string::npos; }

TEST(BadInput, LauncherOptionWithoutValueIsAnErrorNotALoop) {
  const std::string dir = scratch_dir("bad_launcher_option");
  for (const std::string option : {"--duration", "--clock", "--domain", "--state-faults"}) {
    const auto [code, out] = run({"/bin/bash", run_swarm(), scenario("paper_delta.yaml"), option}, dir, "missing");
    EXPECT_EQ(code, 2) << option << ": " << out;  // -1 (still running after 30 s) before the fix
    EXPECT_TRUE(contains(out, option + " needs a value")) << out;
  }
  // A value that is the next option is a missing value too.
  const auto [code, out] = run({"/bin/bash", run_swarm(), scenario("paper_delta.yaml"), "--duration", "--quiet"}, dir, "next");
  EXPECT_EQ(code, 2) << out;
}

TEST(BadInput, LaunchedProcessFailingAtStartEndsTheLaunchWithItsMessage) {
  const std::string dir = scratch_dir("bad_launcher_faults");
  const auto [code, out] = run({"/bin/bash", run_swarm(), scenario("paper_delta.yaml"), "--state-faults", "drop=2",
                                "--domain", "176", "--run-dir", dir + "/run", "--build-dir", build_dir(), "--quiet"},
                               dir, "launcher", 60.0);
  EXPECT_EQ(code, 1) << out;  // -1: the agents and the recorder waited forever before the fix
  EXPECT_TRUE(contains(out, "sim_world ended with exit code 2")) << out;
  EXPECT_TRUE(contains(out, "drop")) << out;  // sim_world's own line naming the bad item
}

std::string bad_scenario(const std::string& name) { return source_dir() + "/tests/data/bad_scenarios/" + name; }

std::size_t line_count(const std::string& text) {
  std::size_t lines = 0;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines += line.empty() ? 0 : 1;
  return lines;
}

// sim_world --check: a summary of a good file, one line and exit 2 for a bad one.
TEST(BadInput, CheckCommandSummarisesOrGivesOneLine) {
  const std::string dir = scratch_dir("bad_check");
  const auto [code, out] = run({exe("sim_world/sim_world"), "--check", scenario("paper_obstacle.yaml")}, dir, "good");
  EXPECT_EQ(code, 0) << out;
  for (const char* part : {"valid scenario 'paper_obstacle'", "vehicles     3 (ids 1-3)", "goal         (", "obstacles    1",
                           "run          "})
    EXPECT_TRUE(contains(out, part)) << part << " missing in: " << out;
  EXPECT_LE(line_count(out), 24u) << "more than a screen: " << out;
  for (const auto& [file, message] : std::vector<std::pair<std::string, std::string>>{
           {"46_yaw_in_degrees.yaml", "is in radians"},
           {"47_tab_indentation.yaml", "line 6: tabs are not allowed in YAML indentation"},
           {"09_vehicle_outside_limits.yaml", "outside the world limits x [-5, 5], y [-5, 5] m"}}) {
    const auto [bad_code, bad_out] = run({exe("sim_world/sim_world"), "--check", bad_scenario(file)}, dir, "bad");
    EXPECT_EQ(bad_code, 2) << file << ": " << bad_out;
    EXPECT_EQ(line_count(bad_out), 1u) << file << ": " << bad_out;
    EXPECT_TRUE(contains(bad_out, message)) << file << ": " << bad_out;
  }
}

// The launcher checks the file with sim_world and ends with that line alone
// (it added "cannot read the vehicle ids" before).
TEST(BadInput, LauncherGivesOneLineForABadScenario) {
  const std::string dir = scratch_dir("bad_launcher_scenario");
  const auto [code, out] = run({"/bin/bash", run_swarm(), bad_scenario("47_tab_indentation.yaml"), "--build-dir",
                                build_dir(), "--run-dir", dir + "/run"},
                               dir, "launcher");
  EXPECT_EQ(code, 2) << out;
  EXPECT_EQ(line_count(out), 1u) << out;
  EXPECT_TRUE(contains(out, "tabs are not allowed in YAML indentation")) << out;
  EXPECT_FALSE(std::filesystem::exists(dir + "/run")) << "a run directory for a file that cannot fly";
}

TEST(BadInput, DirectoryAsScenario) {
  const std::string dir = scratch_dir("bad_directory_scenario");
  {
    const auto [code, out] = run({exe("sim_world/sim_world"), dir, "--domain", "177"}, dir, "sim");
    EXPECT_EQ(code, 2) << out;
    EXPECT_TRUE(contains(out, "is a directory")) << out;  // "file is empty" before
  }
  {
    const auto [code, out] = run({"/bin/bash", run_swarm(), dir, "--build-dir", build_dir()}, dir, "launcher");
    EXPECT_EQ(code, 2) << out;
    EXPECT_TRUE(contains(out, "is not a file")) << out;  // "not found" before
  }
}

TEST(BadInput, GroundStationUnknownCommandIsNamed) {
  const std::string dir = scratch_dir("bad_gs_command");
  const auto [code, out] = run({ground_station(), "bogus"}, dir, "bogus");
  EXPECT_EQ(code, 2) << out;
  EXPECT_TRUE(contains(out, "unknown command 'bogus'")) << out;  // "A subcommand is required" before
  const auto [none_code, none_out] = run({ground_station()}, dir, "none");
  EXPECT_EQ(none_code, 2) << none_out;
}

TEST(BadInput, InjectionHelpListsItsFlags) {
  const std::string dir = scratch_dir("bad_gs_help");
  const auto [code, out] = run({ground_station(), "goal", "--help"}, dir, "goal");
  EXPECT_EQ(code, 0) << out;
  EXPECT_TRUE(contains(out, "--x")) << out;
  EXPECT_TRUE(contains(out, "--y")) << out;
  const auto [obstacle_code, obstacle_out] = run({ground_station(), "obstacle", "--help"}, dir, "obstacle");
  EXPECT_EQ(obstacle_code, 0);
  for (const char* flag : {"--id", "--x", "--y", "--radius"}) EXPECT_TRUE(contains(obstacle_out, flag)) << obstacle_out;
}

TEST(BadInput, InjectionNumbersAreDecimal) {
  const std::string dir = scratch_dir("bad_gs_numbers");
  // Rejected before any DDS traffic: exit 2 at once, not 4 (no swarm) after --wait.
  const auto [code, out] = run({ground_station(), "goal", "--x", "0x10", "--y", "0", "--domain", "178"}, dir, "hex");
  EXPECT_EQ(code, 2) << out;  // taken as 16 before
  EXPECT_TRUE(contains(out, "'0x10' is not a number")) << out;
  const auto [big_code, big_out] = run({ground_station(), "goal", "--x", "1e400", "--y", "0", "--domain", "178"}, dir, "big");
  EXPECT_EQ(big_code, 2) << big_out;
  EXPECT_TRUE(contains(big_out, "out of range")) << big_out;

  const Mission none;
  EXPECT_EQ(parse_injection({"goal", "--x", "1e-400", "--y", "0"}, none).goal.x(), 0.0);  // "not a number" before
  EXPECT_EQ(parse_injection({"goal", "--x", "+2.5", "--y", "-1e1"}, none).goal, Vec2(2.5, -10.0));
  EXPECT_TRUE(std::isnan(parse_injection({"goal", "--x", "nan", "--y", "0"}, none).goal.x()));  // validation's to reject
  for (const std::string bad : {"0x10", "5m", "", "1,5", " 1", "1e", "--"})
    EXPECT_THROW(parse_injection({"goal", "--x", bad, "--y", "0"}, none), std::invalid_argument) << "'" << bad << "'";
}

TEST(BadInput, FormationFlagsCannotAddKeys) {
  const Scenario paper = load_scenario(scenario("paper_delta.yaml"));
  const Mission current = mission_from_scenario(paper);
  ASSERT_EQ(current.formation.leader, 1u);
  const TimelineEvent e = parse_injection({"formation", "--shape", "delta", "--name", "x, leader: 3"}, current);
  ASSERT_TRUE(e.formation);
  EXPECT_EQ(e.formation->name, "x, leader: 3");  // the whole text is the name
  EXPECT_EQ(e.formation->leader, 1u);            // before: leader 3, pasted into the YAML
  EXPECT_THROW(parse_injection({"formation", "--shape", "delta}, leader: {3"}, current), std::invalid_argument);
  EXPECT_THROW(parse_injection({"formation", "--distances", "[[0,2],[2,0]], leader: 3"}, current), std::invalid_argument);
  EXPECT_THROW(parse_injection({"formation", "--members", "1,2]", "--shape", "delta"}, current), std::invalid_argument);
  const TimelineEvent m = parse_injection({"formation", "--members", "1,2,3", "--leader", "2", "--shape", "line"}, current);
  ASSERT_TRUE(m.formation);
  EXPECT_EQ(m.formation->leader, 2u);
}

TEST(BadInput, UnknownAgentIdIsAUsageError) {
  const std::string dir = scratch_dir("bad_agent_id");
  const auto [code, out] = run({exe("agents/agent"), scenario("paper_delta.yaml"), "--id", "9", "--domain", "179"}, dir, "agent");
  EXPECT_EQ(code, 2) << out;  // 1 before
  EXPECT_TRUE(contains(out, "vehicle 9 is not in scenario")) << out;
}

// More vehicles than the wire types carry (kVehiclesMax = 4096 in
// idl/swarm.idl): the parser and the in-process runner take them
// (test_swarm_scale), the DDS processes refuse them with one line, exit 2.
TEST(BadInput, MoreVehiclesThanTheWireCarriesIsRefusedByTheDdsProcesses) {
  const std::string dir = scratch_dir("over_the_wire_bound");
  const std::string path = dir + "/vehicles_4097.yaml";
  {
    std::ofstream file(path);
    file << "name: vehicles_4097\nworld: {limits: {x: [-200, 20], y: [-20, 200], z: [0, 20]}}\nvehicles:\n";
    for (int k = 0; k < 4097; ++k) file << "  - {id: " << k + 1 << ", position: [" << -(k / 65) * 2.6 << ", " << (k % 65) * 2.6 << ", 0]}\n";
    file << "formation: {members: [1, 2, 3], leader: 1, shape: delta, spacing: 2.6}\n";
  }
  const auto [sim_code, sim_out] = run({exe("sim_world/sim_world"), path, "--domain", "180"}, dir, "sim_world");
  EXPECT_EQ(sim_code, 2) << sim_out;
  EXPECT_TRUE(contains(sim_out, "at most 4096 vehicles over DDS")) << sim_out;
  const auto [agent_code, agent_out] = run({exe("agents/agent"), path, "--id", "1", "--domain", "181"}, dir, "agent");
  EXPECT_EQ(agent_code, 2) << agent_out;
  EXPECT_TRUE(contains(agent_out, "at most 4096 vehicles over DDS")) << agent_out;
}

// SWARM_DOMAIN went through atoi: "abc" flew on domain 0.
TEST(BadInput, EnvironmentVariablesAreParsedStrictly) {
  const std::string dir = scratch_dir("bad_environment");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"SWARM_DOMAIN=abc", "SWARM_DOMAIN='abc'"},     {"SWARM_DOMAIN=7x", "SWARM_DOMAIN='7x'"},
      {"SWARM_DOMAIN=233", "0..232"},                  {"SWARM_TRANSPORT=tcp", "SWARM_TRANSPORT='tcp'"},
      {"SWARM_PEERS=10.0.0", "is neither an IPv4 address nor a host name"},   {"SWARM_FAULTS=drop=2", "SWARM_FAULTS='drop=2'"},
  };
  for (const auto& [assignment, message] : cases) {
    for (const std::vector<std::string>& command :
         {std::vector<std::string>{exe("sim_world/sim_world"), scenario("paper_delta.yaml"), "--duration", "1"},
          std::vector<std::string>{exe("agents/agent"), scenario("paper_delta.yaml"), "--id", "1"},
          std::vector<std::string>{ground_station(), "goal", "--x", "1", "--y", "1", "--wait", "1"}}) {
      std::vector<std::string> argv{"/usr/bin/env", assignment};
      argv.insert(argv.end(), command.begin(), command.end());
      const auto [code, out] = run(argv, dir, "env");
      EXPECT_EQ(code, 2) << assignment << " " << command[0] << ": " << out;
      EXPECT_TRUE(contains(out, message)) << assignment << ": " << out;
    }
  }
}

TEST(BadInput, ParticipantOptionsFromEnvironment) {
  std::map<std::string, std::string> env{{"SWARM_DOMAIN", "12"}, {"SWARM_TRANSPORT", "udp"},
                                         {"SWARM_PEERS", "10.0.0.1,10.0.0.2"}, {"SWARM_FAULTS", "drop=0.5,seed=3"}};
  auto lookup = [&env](const char* name) -> const char* {
    const auto it = env.find(name);
    return it == env.end() ? nullptr : it->second.c_str();
  };
  process::CommonFlags flags;
  auto o = process::participant_options(flags, "t", lookup);
  EXPECT_EQ(o.domain_id, 12);
  EXPECT_EQ(o.transport, dds::Transport::kUdpLoopback);
  EXPECT_EQ(o.peers, (std::vector<std::string>{"10.0.0.1", "10.0.0.2"}));
  EXPECT_DOUBLE_EQ(o.faults.drop, 0.5);
  flags.domain = 3;  // the flag wins
  flags.transport = "lan";
  o = process::participant_options(flags, "t", lookup);
  EXPECT_EQ(o.domain_id, 3);
  EXPECT_EQ(o.transport, dds::Transport::kLan);
  env["SWARM_DOMAIN"] = "";  // empty is unset
  EXPECT_EQ(process::participant_options({}, "t", lookup).domain_id, 0);
  for (const char* bad : {"-1", "1.5", " 1", "0x1", "99999999999"}) {
    env["SWARM_DOMAIN"] = bad;
    EXPECT_THROW(process::participant_options({}, "t", lookup), process::UsageError) << bad;
  }
  env["SWARM_DOMAIN"] = "0";
  env["SWARM_PEERS"] = "10.0.0.1,,10.0.0.2";
  EXPECT_THROW(process::participant_options({}, "t", lookup), process::UsageError);
  // Host names are peers too (deployment files and compose name their hosts).
  env["SWARM_PEERS"] = "uav-b,10.0.0.3,discovery_server,ground.lab.example";
  EXPECT_EQ(process::participant_options({}, "t", lookup).peers,
            (std::vector<std::string>{"uav-b", "10.0.0.3", "discovery_server", "ground.lab.example"}));
  for (const char* bad : {"10.0.0.300", "1.2.3", "a..b", "-uav", "uav-", "a b", "10.0.0.1,", "host.", "a/b"}) {
    env["SWARM_PEERS"] = bad;
    EXPECT_THROW(process::participant_options({}, "t", lookup), process::UsageError) << bad;
  }
  env.erase("SWARM_PEERS");
}

// SWARM_ROS2_NAMES is 0 or 1, nothing else; the flag sets it too.
TEST(BadInput, Ros2NamesFromEnvironmentAndFlag) {
  std::map<std::string, std::string> env;
  auto lookup = [&env](const char* name) -> const char* {
    const auto it = env.find(name);
    return it == env.end() ? nullptr : it->second.c_str();
  };
  EXPECT_FALSE(process::participant_options({}, "t", lookup).ros2_names);
  env["SWARM_ROS2_NAMES"] = "1";
  EXPECT_TRUE(process::participant_options({}, "t", lookup).ros2_names);
  env["SWARM_ROS2_NAMES"] = "0";
  EXPECT_FALSE(process::participant_options({}, "t", lookup).ros2_names);
  process::CommonFlags flags;
  flags.ros2_names = true;
  EXPECT_TRUE(process::participant_options(flags, "t", lookup).ros2_names);
  for (const char* bad : {"yes", "true", "2", " 1"}) {
    env["SWARM_ROS2_NAMES"] = bad;
    EXPECT_THROW(process::participant_options({}, "t", lookup), process::UsageError) << bad;
  }
}

TEST(BadInput, DiscoveryServerFromEnvironmentAndFlag) {
  std::map<std::string, std::string> env{{"SWARM_DISCOVERY_SERVER", "127.0.0.1:11811,localhost:11812"}};
  auto lookup = [&env](const char* name) -> const char* {
    const auto it = env.find(name);
    return it == env.end() ? nullptr : it->second.c_str();
  };
  auto o = process::participant_options({}, "t", lookup);
  EXPECT_EQ(o.discovery_servers, (std::vector<std::string>{"127.0.0.1:11811", "localhost:11812"}));
  EXPECT_EQ(o.transport, dds::Transport::kLan) << "a discovery server implies lan";
  process::CommonFlags flags;
  flags.transport = "udp";
  EXPECT_THROW(process::participant_options(flags, "t", lookup), process::UsageError) << "server needs lan";
  env["SWARM_TRANSPORT"] = "local";
  EXPECT_THROW(process::participant_options({}, "t", lookup), process::UsageError) << "server needs lan";
  env.erase("SWARM_TRANSPORT");
  for (const char* bad : {"127.0.0.1", "127.0.0.1:0", "127.0.0.1:70000", "127.0.0.1:x", "no-such-host.invalid:11811", ","}) {
    env["SWARM_DISCOVERY_SERVER"] = bad;
    EXPECT_THROW(process::participant_options({}, "t", lookup), process::UsageError) << bad;
  }
  env.erase("SWARM_DISCOVERY_SERVER");
  flags = {};
  flags.discovery_servers = "10.0.0.5:11811";  // the flag, without any transport chosen
  o = process::participant_options(flags, "t", lookup);
  EXPECT_EQ(o.discovery_servers, (std::vector<std::string>{"10.0.0.5:11811"}));
  EXPECT_EQ(o.transport, dds::Transport::kLan);
}

}  // namespace
}  // namespace swarm::test
