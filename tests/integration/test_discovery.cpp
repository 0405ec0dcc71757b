// Discovery follows the swarm's star (dds/participant.hpp DiscoveryRole):
// every agent process finds sim_world and the ground stations and never
// another agent, told by each participant's own discovery callbacks (the
// "dds: 'NAME' (id N) discovered K participants: ..." line each process logs
// when its participant ends). Multi-process tier, DDS domains 87, 89, 91.
#include <gtest/gtest.h>

#include <map>
#include <regex>
#include <set>

#include "process_harness.hpp"

namespace swarm::test {
namespace {

struct Discovered {
  int participant_id = -1;           // -1: the line names none
  std::multiset<std::string> names;  // the remote participants, by name
};

// The discovery line of a process log (nullopt: none, e.g. the process was killed).
std::optional<Discovered> discovered_in(const std::string& log) {
  static const std::regex line(R"(dds: '[^']+'(?: \(id (\d+)\))? discovered (\d+) participants?(?:: ([^\n]*))?)");
  const std::string text = read_text(log);
  std::smatch m;
  if (!std::regex_search(text, m, line)) return std::nullopt;
  Discovered d;
  if (m[1].matched) d.participant_id = std::stoi(m[1]);
  std::stringstream names(m[3].str());
  std::string name;
  while (std::getline(names, name, ',')) {
    name.erase(0, name.find_first_not_of(' '));
    if (!name.empty()) d.names.insert(name);
  }
  EXPECT_EQ(d.names.size(), std::stoul(m[2])) << log;
  return d;
}

// Distinct agent names: an agent process that lost a race for a participant
// id was seen under its first id too (it announced itself before it let go).
std::size_t agents_among(const Discovered& d) {
  std::set<std::string> agents;
  for (const auto& name : d.names)
    if (name.rfind("agent", 0) == 0) agents.insert(name);
  return agents.size();
}

// paper_delta in lockstep, one agent process per vehicle, a recorder and a
// one-shot injection: it settles as it always did, each agent discovered
// exactly sim_world and the recorder, sim_world and the recorder every agent,
// the injector sim_world alone.
TEST(Discovery, AgentsDiscoverOnlyTheHubsAndTheSwarmSettles) {
  const std::string dir = scratch_dir("discovery_star");
  Swarm swarm(dir, 87, scenario("paper_delta.yaml"));
  swarm.start_sim({"--clock", "lockstep", "--min-state-readers", "4", "--duration", "150"});
  for (int id : {1, 2, 3}) swarm.start_agent(id);
  const std::string run = dir + "/run";
  swarm.start_recorder(run, {"--duration", "150", "--until-settled", "--quiet"});
  ASSERT_TRUE(wait_for_sim_time(run, 5.0, 90.0)) << read_text(dir + "/sim_world.log");
  // Obstacle far off the course: the injector must reach sim_world, nothing else.
  EXPECT_EQ(swarm.inject({"obstacle", "add", "--id", "9", "--x", "18", "--y", "18", "--radius", "0.5"}, "inject.log"), 0)
      << read_text(dir + "/inject.log");
  EXPECT_EQ(swarm.recorder->wait(180.0), 0) << read_text(dir + "/ground_station.log");
  EXPECT_EQ(read_json(run + "/summary.json")["settled"], true);
  for (auto& agent : swarm.agents) EXPECT_EQ(agent->stop(), 0);
  EXPECT_EQ(swarm.sim->stop(), 0);

  const auto sim = discovered_in(dir + "/sim_world.log");
  ASSERT_TRUE(sim) << read_text(dir + "/sim_world.log");
  EXPECT_EQ(sim->participant_id, 119);
  EXPECT_EQ(agents_among(*sim), 3u) << "sim_world must discover every agent";
  EXPECT_GE(sim->names.count("ground_station"), 2u) << "the recorder and the injector";
  const auto recorder = discovered_in(dir + "/ground_station.log");
  ASSERT_TRUE(recorder);
  EXPECT_EQ(recorder->participant_id, 115);
  EXPECT_EQ(agents_among(*recorder), 3u) << "the recorder reads every agent's status";
  EXPECT_GE(recorder->names.count("sim_world"), 1u);
  std::set<int> ids;
  for (int id : {1, 2, 3}) {
    const std::string log = dir + "/agent_" + std::to_string(id) + ".log";
    const auto agent = discovered_in(log);
    ASSERT_TRUE(agent) << read_text(log);
    EXPECT_EQ(agents_among(*agent), 0u) << "agent " << id << " discovered another agent: " << read_text(log);
    EXPECT_EQ(std::set<std::string>(agent->names.begin(), agent->names.end()),
              (std::set<std::string>{"ground_station", "sim_world"}))
        << log;
    EXPECT_GE(agent->participant_id, 0);
    EXPECT_LE(agent->participant_id, 114);
    ids.insert(agent->participant_id);
  }
  EXPECT_EQ(ids.size(), 3u) << "one participant id per agent process";
  const auto injector = discovered_in(dir + "/inject.log");
  ASSERT_TRUE(injector) << read_text(dir + "/inject.log");
  EXPECT_EQ(std::set<std::string>(injector->names.begin(), injector->names.end()), (std::set<std::string>{"sim_world"}));
}

// A second sim_world on the same domain and host cannot take the simulator's
// participant id: one line saying so and exit 1, never a swarm that silently
// discovers half its processes.
TEST(Discovery, SecondSimulatorOnTheDomainIsRefusedWithOneLine) {
  const std::string dir = scratch_dir("discovery_second_sim");
  Swarm swarm(dir, 89, scenario("paper_delta.yaml"));
  swarm.start_sim({"--clock", "lockstep", "--duration", "5", "--start-timeout", "60"});
  ASSERT_TRUE(wait_for_text(dir + "/sim_world.log", "waiting (", 30.0)) << read_text(dir + "/sim_world.log");
  Process second({exe("sim_world/sim_world"), scenario("paper_delta.yaml"), "--domain", "89", "--clock", "lockstep"},
                 dir + "/second.log");
  EXPECT_EQ(second.wait(30.0), 1) << read_text(dir + "/second.log");
  EXPECT_NE(read_text(dir + "/second.log").find("participant id 119 (the simulator's"), std::string::npos)
      << read_text(dir + "/second.log");
}

}  // namespace
}  // namespace swarm::test
