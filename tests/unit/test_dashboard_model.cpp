// The dashboard's model (ground_station/dashboard_model.hpp): the JSON of the
// HTTP API and the strict parsing of its request bodies into CLI words.
#include <gtest/gtest.h>

#include <random>
#include <stdexcept>
#include <tuple>

#include <nlohmann/json.hpp>

#include "ground_station/dashboard_model.hpp"
#include "ground_station/injection.hpp"

namespace swarm {
namespace {

using nlohmann::json;
using Words = std::vector<std::string>;

Mission delta_mission() {
  Mission m;
  m.formation.name = "delta";
  m.formation.members = {1, 2, 3};
  m.formation.leader = 1;
  m.formation.edges = {{1, 2, 2.0}, {1, 3, 2.0}, {2, 3, 2.0}};
  m.goal = Vec2(3, 2);
  Obstacle o;
  o.id = 4;
  o.center = Vec2(1, 1);
  o.radius = 0.5;
  m.obstacles = {o};
  return m;
}

std::vector<VehicleSnapshot> triangle(double side) {
  std::vector<VehicleSnapshot> v(3);
  v[0].id = 1;
  v[1].id = 2;
  v[1].state.position = {side, 0, 1};
  v[2].id = 3;
  v[2].state.position = {side / 2, side * std::sqrt(3.0) / 2, 1};
  v[0].state.position.z() = 1;
  v[2].mode = VehicleMode::kFailsafe;
  return v;
}

TEST(DashboardModel, StateCarriesVehiclesErrorsMissionAndHealth) {
  DashboardModel model(0.05);
  WorldView world;
  world.scenario = "paper_delta";
  model.set_world(world);
  model.set_mission(delta_mission(), 0.0);
  model.on_state(12.5, 1250, true, 9.5, triangle(2.5), 1.0);
  AgentHealth h;
  h.loop_period = 0.01;
  h.neighbours_lost = 1;
  h.received_wall_s = 0.5;
  model.on_status(2, h);
  const json s = json::parse(model.state_json(1.2));
  EXPECT_EQ(s["scenario"], "paper_delta");
  EXPECT_TRUE(s["connected"].get<bool>());
  EXPECT_DOUBLE_EQ(s["time"].get<double>(), 12.5);
  EXPECT_EQ(s["clock"], "lockstep");
  EXPECT_DOUBLE_EQ(s["speed"].get<double>(), 9.5);
  ASSERT_EQ(s["vehicles"].size(), 3u);
  EXPECT_EQ(s["vehicles"][1]["id"], 2);
  EXPECT_DOUBLE_EQ(s["vehicles"][1]["position"][0].get<double>(), 2.5);
  EXPECT_EQ(s["vehicles"][2]["mode"], "failsafe");
  // Every side is 2.5 m for 2 m wanted: error L_ijd - L_ij = -0.5 on each edge (eq. 16).
  EXPECT_NEAR(s["errors"]["max"].get<double>(), 0.5, 1e-4);
  ASSERT_EQ(s["errors"]["pairs"].size(), 3u);
  EXPECT_NEAR(s["errors"]["pairs"][0][3].get<double>(), -0.5, 1e-4);
  EXPECT_NEAR(s["errors"]["min_separation"].get<double>(), 2.5, 1e-4);
  EXPECT_EQ(s["mission"]["revisions"]["goal"], 1);
  EXPECT_EQ(s["mission"]["obstacles"][0]["id"], 4);
  ASSERT_EQ(s["health"].size(), 1u);
  EXPECT_EQ(s["health"][0]["neighbours_lost"], 1);
  EXPECT_NEAR(s["health"][0]["age"].get<double>(), 0.7, 1e-3);
  // 5 s without a state: no longer connected.
  EXPECT_FALSE(json::parse(model.state_json(6.0))["connected"].get<bool>());
}

// The page's stream leaves out velocities and, in most states, the health;
// the vehicles, errors and mission are those of the full state.
TEST(DashboardModel, StreamedStateLeavesOutVelocityAndHealthWhenAsked) {
  DashboardModel model(0.05);
  model.set_mission(delta_mission(), 0.0);
  model.on_state(12.5, 1250, true, 9.5, triangle(2.5), 1.0);
  model.on_status(2, AgentHealth{});
  const json full = json::parse(model.state_json(1.2));
  const json lean = json::parse(model.state_json(1.2, StateParts{false, false}));
  EXPECT_EQ(full["vehicles"][0]["velocity"].size(), 3u);
  EXPECT_FALSE(lean["vehicles"][0].contains("velocity"));
  EXPECT_EQ(full["health"].size(), 1u);
  EXPECT_TRUE(lean["health"].is_null());
  EXPECT_EQ(lean["vehicles"][1]["position"], full["vehicles"][1]["position"]);
  EXPECT_EQ(lean["errors"], full["errors"]);
  EXPECT_EQ(lean["mission"], full["mission"]);
  EXPECT_EQ(json::parse(model.state_json(1.2, StateParts{false, true}))["health"], full["health"]);

  // Pair errors flat, their ids with the first state of a stream and after a change only.
  std::uint64_t pairs_sent = 0;
  const json first = json::parse(model.state_json(1.2, StateParts{false, false, &pairs_sent}));
  EXPECT_FALSE(first["errors"].contains("pairs"));
  EXPECT_EQ(first["errors"]["pair_ids"], json({1, 2, 1, 3, 2, 3}));
  ASSERT_EQ(first["errors"]["pair_errors"].size(), 3u);
  for (std::size_t p = 0; p < 3; ++p) EXPECT_EQ(first["errors"]["pair_errors"][p], full["errors"]["pairs"][p][3]);
  EXPECT_FALSE(json::parse(model.state_json(1.3, StateParts{false, false, &pairs_sent}))["errors"].contains("pair_ids"));
  auto two = triangle(2.5);
  two.pop_back();  // vehicle 3 gone: only the edge 1-2 is left
  model.on_state(12.51, 1251, true, 9.5, two, 1.3);
  const json after = json::parse(model.state_json(1.4, StateParts{false, false, &pairs_sent}));
  EXPECT_EQ(after["errors"]["pair_ids"], json({1, 2}));
  EXPECT_EQ(after["errors"]["pair_errors"].size(), 1u);
}

TEST(DashboardModel, MissionChangesAreEventsWithTheirRevisions) {
  DashboardModel model;
  Mission m = delta_mission();
  model.set_mission(m, 0);
  model.set_mission(m, 0);  // unchanged: no second event
  m.goal = Vec2(5, -1);
  m.revisions.goal = 2;
  model.set_mission(m, 0);
  model.add_event(3.0, "failsafe_enter", "vehicle 2 entered failsafe", 0);
  const json e = json::parse(model.events_json(0));
  ASSERT_EQ(e["events"].size(), 3u);
  EXPECT_EQ(e["events"][1]["kind"], "mission");
  EXPECT_NE(e["events"][1]["text"].get<std::string>().find("goal (5, -1) rev 2"), std::string::npos) << e.dump();
  EXPECT_EQ(json::parse(model.events_json(2))["events"].size(), 1u);
  EXPECT_EQ(e["last_event"], 3);
  const json mission = json::parse(model.mission_json());
  EXPECT_EQ(mission["formation"]["edges"].size(), 3u);
  EXPECT_EQ(mission["revisions"]["goal"], 2);
}

TEST(DashboardModel, HistoryIsSampledAndRestartsWithTheSimulator) {
  DashboardModel model;
  model.set_mission(delta_mission(), 0);
  for (int i = 0; i <= 100; ++i) model.on_state(i * 0.01, i, false, 1, triangle(2.0), 0);
  EXPECT_EQ(json::parse(model.history_json())["time"].size(), 11u);  // every 0.1 s
  model.on_state(0.0, 0, false, 1, triangle(2.0), 0);                // a new simulator
  EXPECT_EQ(json::parse(model.history_json())["time"].size(), 1u);
}

// The change a POST body asks for, as the API computes it.
TimelineEvent from_body(const std::string& item, const std::string& body, const Mission& m) {
  return injection_event(request_from_json(item, body, m), m);
}

void expect_same_change(const TimelineEvent& a, const TimelineEvent& b, const std::string& what) {
  EXPECT_EQ(a.kind, b.kind) << what;
  EXPECT_EQ(a.goal, b.goal) << what;
  EXPECT_EQ(a.obstacle.id, b.obstacle.id) << what;
  EXPECT_EQ(a.obstacle.center, b.obstacle.center) << what;
  EXPECT_EQ(a.obstacle.radius, b.obstacle.radius) << what;
  EXPECT_EQ(a.leader, b.leader) << what;
  ASSERT_EQ(a.formation.has_value(), b.formation.has_value()) << what;
  if (!a.formation) return;
  EXPECT_EQ(a.formation->name, b.formation->name) << what;
  EXPECT_EQ(a.formation->members, b.formation->members) << what;
  EXPECT_EQ(a.formation->leader, b.formation->leader) << what;
  ASSERT_EQ(a.formation->edges.size(), b.formation->edges.size()) << what;
  for (std::size_t k = 0; k < a.formation->edges.size(); ++k) {
    EXPECT_EQ(a.formation->edges[k].id_i, b.formation->edges[k].id_i) << what;
    EXPECT_EQ(a.formation->edges[k].id_j, b.formation->edges[k].id_j) << what;
    EXPECT_EQ(a.formation->edges[k].distance, b.formation->edges[k].distance) << what;
  }
}

// One vocabulary: a body asks for exactly the change of the CLI words it
// spells (ground_station/injection.hpp's table is read by both).
TEST(DashboardRequests, BodiesAskForTheChangeOfTheSameCliWords) {
  const Mission m = delta_mission();
  const std::vector<std::tuple<std::string, std::string, Words>> same = {
      {"goal", R"({"x": 5, "y": -1.25})", {"goal", "--x", "5", "--y", "-1.25"}},
      {"clear-goal", "", {"clear-goal"}},
      {"obstacle", R"({"action":"add","x":1,"y":0,"radius":0.4})",  // the next free id
       {"obstacle", "add", "--id", "5", "--x", "1", "--y", "0", "--radius", "0.4"}},
      {"obstacle", R"({"action":"move","id":4,"x":-2,"y":1,"radius":0.3})",
       {"obstacle", "move", "--id", "4", "--x", "-2", "--y", "1", "--radius", "0.3"}},
      {"obstacle", R"({"action":"remove","id":4})", {"obstacle", "remove", "--id", "4"}},
      {"leader", R"({"id":2})", {"leader", "--id", "2"}},
      {"formation", R"({"shape":"line","spacing":2,"members":[1,2,3]})",
       {"formation", "--shape", "line", "--spacing", "2", "--members", "1,2,3"}},
      {"formation", R"({"distances":[[0,2.5],[2.5,0]],"members":[1,2],"leader":2,"name":"pair"})",
       {"formation", "--distances", "[[0,2.5],[2.5,0]]", "--members", "1,2", "--leader", "2", "--name", "pair"}},
  };
  for (const auto& [item, body, words] : same) expect_same_change(from_body(item, body, m), parse_injection(words, m), body);
  // A line of 3 at 2 m: two edges of 2 m along the line (and its brace).
  const TimelineEvent line = from_body("formation", R"({"shape":"line","spacing":2})", m);
  ASSERT_TRUE(line.formation);
  EXPECT_EQ(line.formation->members, (std::vector<VehicleId>{1, 2, 3}));
  for (const auto& e : line.formation->edges) EXPECT_TRUE(e.distance == 2.0 || e.distance == 4.0) << e.distance;
  EXPECT_EQ(from_body("obstacle", R"({"action":"add","x":1,"y":0,"radius":0.4})", m).obstacle.id, 5u);
  // A double arrives unchanged (no trip through text).
  const TimelineEvent goal = from_body("goal", R"({"x": 0.1, "y": 3.0000000000000004})", m);
  EXPECT_EQ(goal.goal.x(), 0.1);
  EXPECT_EQ(goal.goal.y(), 3.0000000000000004);
}

// The help, the CLI's command list and the API name the same verbs.
TEST(DashboardRequests, EveryVerbOfTheTableIsInTheHelpAndTheApi) {
  const Mission m = delta_mission();
  const std::string help = injection_help();
  for (const InjectionVerb& verb : injection_verbs()) {
    EXPECT_NE(help.find("  " + verb.name), std::string::npos) << verb.name;
    EXPECT_NE(injection_verb_names().find(verb.name), std::string::npos) << verb.name;
    for (const InjectionField& f : verb.fields) EXPECT_NE(help.find("--" + f.name + " "), std::string::npos) << f.name;
    try {
      request_from_json(verb.name, "{}", m);
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()).find("unknown item"), std::string::npos) << verb.name << ": " << e.what();
    }
  }
  EXPECT_NE(help.find("obstacle add --id N --x X --y Y --radius R"), std::string::npos) << help;
  EXPECT_THROW(request_from_json("teleport", "{}", m), std::invalid_argument);
}

TEST(DashboardRequests, BadBodiesAreRefusedWithAMessage) {
  const Mission m = delta_mission();
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"goal", "not json"},
      {"goal", R"({"x": NaN, "y": 1})"},
      {"goal", R"({"x": "5", "y": 1})"},
      {"goal", R"({"x": 5})"},
      {"goal", R"({"x": 5, "y": 1, "z": 2})"},
      {"goal", R"([5, 1])"},
      {"goal", R"({"x": null, "y": 1})"},
      {"goal", R"({"x": 1e999, "y": 1})"},
      {"clear-goal", R"({"x": 1})"},
      {"obstacle", R"({"x": 1, "y": 1, "radius": 1})"},
      {"obstacle", R"({"action": "explode", "id": 1})"},
      {"obstacle", R"({"action": "move", "x": 1, "y": 1, "radius": 1})"},
      {"obstacle", R"({"action": "remove", "id": 1.5})"},
      {"obstacle", R"({"action": "remove", "id": -3})"},
      {"obstacle", R"({"action": "remove", "id": 1, "x": 2})"},
      {"leader", R"({"id": "2"})"},
      {"leader", R"({"id": 0})"},
      {"formation", R"({"spacing": 2})"},
      {"formation", R"({"shape": 3})"},
      {"formation", R"({"shape": "line", "members": []})"},
      {"formation", R"({"shape": "line", "members": [1, "x"]})"},
      {"formation", R"({"distances": [[0, "2"], [2, 0]]})"},
      {"formation", R"({"distances": 5})"},
      {"teleport", R"({})"},
  };
  for (const auto& [item, body] : bad) {
    try {
      from_body(item, body, m);
      ADD_FAILURE() << item << " " << body << " was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_GT(std::string(e.what()).size(), 5u) << body;
    }
  }
}

// Random bytes and mutated bodies: only std::invalid_argument ever leaves.
TEST(DashboardRequests, RandomBodiesNeverThrowAnythingElse) {
  const Mission m = delta_mission();
  std::mt19937 rng(14);
  const std::vector<std::string> seeds = {R"({"x": 5, "y": -1})", R"({"action":"add","x":1,"y":0,"radius":0.4})",
                                          R"({"shape":"line","spacing":2,"members":[1,2,3]})", R"({"distances":[[0,2],[2,0]]})"};
  const std::vector<std::string> items = {"goal", "clear-goal", "obstacle", "formation", "leader"};
  for (int i = 0; i < 20000; ++i) {
    std::string body = seeds[rng() % seeds.size()];
    const int edits = 1 + static_cast<int>(rng() % 6);
    for (int k = 0; k < edits && !body.empty(); ++k) {
      const std::size_t at = rng() % body.size();
      switch (rng() % 3) {
        case 0: body[at] = static_cast<char>(rng() % 256); break;
        case 1: body.erase(at, 1); break;
        default: body.insert(at, 1, "{}[]\",:0123456789e-.nulltruefalse"[rng() % 33]); break;
      }
    }
    try {
      from_body(items[rng() % items.size()], body, m);
    } catch (const std::invalid_argument&) {
    } catch (const std::exception& e) {
      FAIL() << "body " << body << " threw " << e.what();
    }
  }
}

}  // namespace
}  // namespace swarm
