// Interop tier (label interop, DDS domains 79-84): the real sim_world, agents
// and recorder (Fast DDS) fly paper_delta in lockstep while cyclone_peer (Cyclone
// DDS, types compiled by idlc from the same idl/swarm.idl) takes part as a
// lockstep recorder, reads vehicle 1's view (swarm/vehicle_1/view), reads the
// mission, publishes a goal and an out-of-limits goal. docs/interop.md.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "process_harness.hpp"

namespace swarm::test {
namespace {

std::vector<std::string> lines_of(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

std::size_t count_of(const std::string& text, const std::string& needle) {
  std::size_t n = 0;
  for (auto at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
  return n;
}

struct InteropFlight {
  std::string transport;     // the swarm's --transport (udp, lan)
  std::string cyclone_xml;   // tests/interop/cyclone_<transport>.xml
  int domain;
  bool ros2_names = false;
};

// 40 s of simulated time (4000 ticks of 3 vehicles); the goal at tick 1000,
// the out-of-limits one at tick 2000 (once the first is applied).
constexpr int kDuration = 40;
constexpr int kGoalTick = 1000;
constexpr int kBadGoalTick = 2000;

void fly_with_cyclone(const std::string& name, const InteropFlight& f) {
  const std::string dir = scratch_dir(name);
  Swarm swarm(dir, f.domain, scenario("paper_delta.yaml"));
  std::vector<std::string> dds = {"--transport", f.transport};
  if (f.ros2_names) dds.push_back("--ros2-names");
  auto with = [&dds](std::vector<std::string> v) {
    v.insert(v.end(), dds.begin(), dds.end());
    return v;
  };
  // 5 state readers: 3 agents, the recorder and Cyclone; both recorders
  // acknowledge every tick, so neither misses one.
  // The simulator flies 1 s longer than the recorder records: a recorder
  // waiting for the very last tick could miss it (the simulator ends right
  // after publishing it, best-effort).
  swarm.start_sim(with({"--clock", "lockstep", "--min-state-readers", "5", "--duration", std::to_string(kDuration + 1),
                        "--start-timeout", "120"}));
  for (int id : {1, 2, 3}) swarm.start_agent(id, dds);
  swarm.start_recorder(dir + "/run", with({"--duration", std::to_string(kDuration), "--quiet"}));
  std::vector<std::string> peer = {"/usr/bin/env",
                                   "CYCLONEDDS_URI=file://" + source_dir() + "/tests/interop/" + f.cyclone_xml,
                                   SWARM_CYCLONE_PEER,
                                   "--domain",
                                   std::to_string(f.domain),
                                   "--states",
                                   dir + "/cyclone_states.csv",
                                   "--goal",
                                   "4,1",
                                   "--goal-tick",
                                   std::to_string(kGoalTick),
                                   "--bad-goal-tick",
                                   std::to_string(kBadGoalTick),
                                   "--min-ticks",
                                   std::to_string(kDuration * 100 - 100),
                                   "--view-of",
                                   "1",
                                   "--timeout",
                                   "240"};
  if (f.ros2_names) peer.push_back("--ros2-names");
  Process cyclone(peer, dir + "/cyclone.log");

  ASSERT_EQ(swarm.recorder->wait(240.0), 0) << read_text(dir + "/ground_station.log");
  ASSERT_EQ(swarm.sim->wait(60.0), 0) << read_text(dir + "/sim_world.log");
  const int cyclone_code = cyclone.wait(60.0);
  const std::string cyclone_log = read_text(dir + "/cyclone.log");
  std::cout << cyclone_log;
  ASSERT_EQ(cyclone_code, 0) << cyclone_log;

  // Every tick Cyclone read equals the recorder's: the same lines, byte for
  // byte, as far as the recorder recorded (it stops at --duration; the
  // simulator goes on for 100 ticks, Cyclone with it).
  const auto recorded = lines_of(dir + "/run/states.csv");
  const auto seen = lines_of(dir + "/cyclone_states.csv");
  ASSERT_GE(recorded.size(), 1u + 3u * (kDuration * 100 - 100)) << "the recorder recorded too little to compare";
  ASSERT_GE(seen.size(), recorded.size());
  std::size_t differing = 0;
  for (std::size_t i = 0; i < recorded.size(); ++i)
    if (recorded[i] != seen[i] && differing++ < 5) ADD_FAILURE() << "line " << i + 1 << ": recorder '" << recorded[i] << "', cyclone '" << seen[i] << "'";
  EXPECT_EQ(differing, 0u);
  EXPECT_LE(seen.size() - recorded.size(), 3u * 100) << "cyclone read more ticks than the simulator flew after the recorder";

  // The swarm applied Cyclone's goal and kept it: the recorder's final goal.
  const auto s = read_json(dir + "/run/summary.json");
  EXPECT_EQ(s["state_ticks_missed"].get<int>(), 0);
  ASSERT_TRUE(s["goal"].is_array()) << s.dump();
  EXPECT_DOUBLE_EQ(s["goal"][0].get<double>(), 4.0);
  EXPECT_DOUBLE_EQ(s["goal"][1].get<double>(), 1.0);
  // The out-of-limits goal was refused by every process that validates the
  // mission, once (reliable: one sample).
  for (const std::string log : {"sim_world.log", "agent_1.log", "agent_2.log", "agent_3.log", "ground_station.log"})
    EXPECT_EQ(count_of(read_text(dir + "/" + log), "mission: rejected goal revision"), 1u) << log;
  // The recorder and Cyclone (a recorder that lost liveliness under load and
  // came back would join twice: at least two).
  EXPECT_GE(count_of(read_text(dir + "/sim_world.log"), "a recorder joined"), 2u) << "Cyclone did not join the lockstep";
}

TEST(Interop, CycloneReadsEveryLockstepTickAndCommandsTheSwarmOverUdp) {
  fly_with_cyclone("interop_udp", {"udp", "cyclone_udp.xml", 79});
}

TEST(Interop, CycloneReadsEveryLockstepTickAndCommandsTheSwarmOverLan) {
  fly_with_cyclone("interop_lan", {"lan", "cyclone_lan.xml", 80});
}

// Every process with --ros2-names (topics rt/swarm/..., types
// swarm_msgs::msg::dds_::X_), Cyclone reading and commanding under the same
// names, as a ROS 2 node on rmw_cyclonedds_cpp would.
TEST(Interop, CycloneFollowsPaperDeltaUnderRos2Names) {
  InteropFlight f{"udp", "cyclone_udp.xml", 81};
  f.ros2_names = true;
  fly_with_cyclone("interop_ros2", f);
}

}  // namespace
}  // namespace swarm::test
