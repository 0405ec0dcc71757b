// `ground_station serve` against a real flying swarm (multi-process tier):
// its HTTP API read and written with a plain HTTP client (cpp-httplib),
// what it publishes checked in the recorder's files. DDS domains 100-103.
#include <gtest/gtest.h>

#include <csignal>
#include <regex>

#include <httplib.h>

#include "dashboard_harness.hpp"
#include "process_harness.hpp"

namespace swarm::test {
namespace {

using nlohmann::json;

json post(httplib::Client& http, const std::string& path, const std::string& body, int* status,
          const std::string& type = "application/json") {
  const auto r = http.Post(path.c_str(), body, type.c_str());
  if (!r) {
    *status = -1;
    return json();
  }
  *status = r->status;
  return json::parse(r->body, nullptr, false);
}

TEST(Dashboard, ServesALiveSwarmAndValidatesEveryChangeLikeTheCli) {
  const std::string dir = scratch_dir("dashboard_api");
  // The server first, on an empty domain: the swarm starts later. Before
  // tick 0 the simulator waits for 6 state readers: 3 agents, the recorder,
  // and the server's 2 (its MissionClient's and its feed's).
  Dashboard dash(dir, 100);
  ASSERT_GT(dash.port, 0) << read_text(dir + "/serve.log");
  httplib::Client http("127.0.0.1", dash.port);
  http.set_read_timeout(20, 0);
  {
    const auto r = http.Get("/api/state");
    ASSERT_TRUE(r);
    const json s = json::parse(r->body);
    EXPECT_FALSE(s["connected"].get<bool>());
    EXPECT_FALSE(s["controls"]["enabled"].get<bool>());
    int status = 0;
    post(http, "/api/goal", R"({"x": 1, "y": 1})", &status);
    EXPECT_EQ(status, 503);  // no swarm to steer yet
  }
  Swarm swarm(dir, 100, scenario("paper_delta.yaml"));
  const std::string run = dir + "/run";
  swarm.start_sim({"--clock", "lockstep", "--min-state-readers", "6", "--duration", "400"});
  for (int id : {1, 2, 3}) swarm.start_agent(id);
  swarm.start_recorder(run, {"--duration", "300", "--quiet"});

  // The page's own files, embedded in the executable.
  const auto page = http.Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_NE(page->body.find("dashboard.js"), std::string::npos);
  EXPECT_EQ(http.Get("/dashboard.js")->status, 200);
  EXPECT_EQ(http.Get("/nothing")->status, 404);

  // Live state: three vehicles whose time advances, the mission at revision 1.
  json s = dash.wait_state([](const json& j) { return j["vehicles"].size() == 3 && j["time"].is_number() && j["time"] > 5.0; }, 120.0);
  ASSERT_FALSE(s.is_null()) << read_text(dir + "/serve.log");
  EXPECT_EQ(s["scenario"], "paper_delta");
  EXPECT_EQ(s["clock"], "lockstep");
  EXPECT_TRUE(s["controls"]["enabled"].get<bool>()) << s["controls"].dump();
  EXPECT_EQ(s["vehicles"][0]["position"].size(), 3u);
  EXPECT_EQ(s["vehicles"][0]["velocity"].size(), 3u);
  EXPECT_EQ(s["vehicles"][0]["mode"], "active");
  EXPECT_EQ(s["errors"]["pairs"].size(), 3u);
  EXPECT_TRUE(s["errors"]["max"].is_number());
  EXPECT_EQ(s["mission"]["revisions"]["goal"], 1);
  const double t0 = s["time"];
  s = dash.wait_state([&](const json& j) { return j["time"] > t0 + 1.0; }, 60.0);
  ASSERT_FALSE(s.is_null());
  EXPECT_GE(s["health"].size(), 3u);

  // The stream the page reads: Server-Sent Events, each one a whole state.
  {
    std::string buffer;
    std::vector<json> events;
    http.Get("/api/stream", [&](const char* data, std::size_t length) {
      buffer.append(data, length);
      for (std::size_t end; (end = buffer.find("\n\n")) != std::string::npos; buffer.erase(0, end + 2))
        if (buffer.rfind("data: ", 0) == 0) events.push_back(json::parse(buffer.substr(6, end - 6), nullptr, false));
      return events.size() < 3;  // false ends the request
    });
    ASSERT_EQ(events.size(), 3u);
    for (const auto& e : events) EXPECT_EQ(e["vehicles"].size(), 3u) << e.dump().substr(0, 200);
  }

  // Bad bodies: 400 with a message, nothing published.
  const json before = json::parse(http.Get("/api/mission")->body);
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"/api/goal", "not json"},
      {"/api/goal", R"({"x": NaN, "y": 1})"},
      {"/api/goal", R"({"x": "5", "y": 1})"},
      {"/api/goal", R"({"x": 5})"},
      {"/api/goal", R"({"x": 1e6, "y": 0})"},             // outside the world limits (validate_goal)
      {"/api/goal", R"({"x": 1e999, "y": 0})"},
      {"/api/obstacle", R"({"action": "add", "x": 0, "y": 0, "radius": -1})"},
      {"/api/obstacle", R"({"action": "remove", "id": 77})"},  // no such obstacle (apply_event)
      {"/api/leader", R"({"id": 9})"},                   // not a vehicle of the formation
      {"/api/formation", R"({"shape": "pentagram"})"},
      {"/api/formation", R"({"distances": [[0, 2, 2], [2, 0, 2], [2, 3, 0]]})"},  // not symmetric
      {"/api/goal", std::string(100 * 1024, '{')},     // too large for the 16 kB limit
  };
  for (const auto& [path, body] : bad) {
    int status = 0;
    const json answer = post(http, path, body, &status);
    EXPECT_EQ(status, 400) << path << " " << body.substr(0, 80);
    ASSERT_TRUE(answer.is_object()) << body.substr(0, 80);
    EXPECT_FALSE(answer["error"].get<std::string>().empty());
  }
  int status = 0;
  post(http, "/api/goal", R"({"x": 1, "y": 1})", &status, "text/plain");  // a cross-site form's type
  EXPECT_EQ(status, 400);
  post(http, "/api/goal", std::string(2 * 1024 * 1024, ' '), &status);  // beyond the server's payload limit
  EXPECT_EQ(status, 413);
  // An obstacle on top of a vehicle: the CLI's check, its message. Where the
  // vehicle is now, 5 m wide: the swarm keeps flying while the request is
  // answered (a loaded machine took seconds), and paper_delta's whole flight
  // is under 4 m, so the vehicle is still under it then.
  const json now = json::parse(http.Get("/api/state")->body);
  const double vx = now["vehicles"][0]["position"][0], vy = now["vehicles"][0]["position"][1];
  const json on_vehicle = post(http, "/api/obstacle", json{{"action", "add"}, {"x", vx}, {"y", vy}, {"radius", 5.0}}.dump(), &status);
  EXPECT_EQ(status, 400);
  EXPECT_NE(on_vehicle["error"].get<std::string>().find("rejected"), std::string::npos) << on_vehicle.dump();
  EXPECT_EQ(json::parse(http.Get("/api/mission")->body)["revisions"], before["revisions"]) << "a refused change was published";

  // Good changes: a new revision each, answered, in GET /api/mission.
  json ok = post(http, "/api/goal", R"({"x": 5, "y": -1})", &status);
  EXPECT_EQ(status, 200) << ok.dump();
  EXPECT_EQ(ok["revisions"]["goal"], 2) << ok.dump();
  ok = post(http, "/api/obstacle", R"({"action": "add", "x": -4, "y": 6, "radius": 0.3})", &status);
  EXPECT_EQ(status, 200) << ok.dump();
  json mission = json::parse(http.Get("/api/mission")->body);
  EXPECT_EQ(mission["revisions"]["obstacles"], 2);
  bool found = false;
  for (const auto& o : mission["obstacles"]) found = found || (o["x"] == -4 && o["y"] == 6 && o["radius"] == 0.3);
  EXPECT_TRUE(found) << mission.dump();
  ok = post(http, "/api/leader", R"({"id": 2})", &status);
  EXPECT_EQ(status, 200) << ok.dump();
  EXPECT_EQ(json::parse(http.Get("/api/mission")->body)["formation"]["leader"], 2);
  // The events list names the changes with their revisions.
  const json events = json::parse(http.Get("/api/events?since=0")->body);
  std::string all;
  for (const auto& e : events["events"]) all += e["text"].get<std::string>() + "\n";
  EXPECT_NE(all.find("goal (5, -1) rev 2"), std::string::npos) << all;
  EXPECT_EQ(http.Get("/api/events?since=abc")->status, 400);

  // The swarm flew there: the recorder's files, not the server's word.
  ASSERT_EQ(swarm.recorder->wait(300.0), 0) << read_text(dir + "/ground_station.log");
  const json summary = read_json(run + "/summary.json");
  EXPECT_DOUBLE_EQ(summary["goal"][0].get<double>(), 5.0);
  EXPECT_LT(summary["goal_error_m"].get<double>(), 0.1);
  EXPECT_NE(read_text(run + "/mission.csv").find(",goal,2,5,-1"), std::string::npos);

  // Still up after all of it; Ctrl-C ends it cleanly.
  ASSERT_TRUE(dash.process->running()) << read_text(dir + "/serve.log");
  dash.process->signal(SIGINT);
  EXPECT_EQ(dash.process->wait(10.0), 0) << read_text(dir + "/serve.log");
}

TEST(Dashboard, BadCommandLinesAreOneLineAndExitCode2) {
  const std::string dir = scratch_dir("dashboard_cli");
  {
    Process p({exe("ground_station/ground_station"), "--domain", "101", "serve", "--port", "70000"}, dir + "/port.log");
    EXPECT_EQ(p.wait(20.0), 2) << read_text(dir + "/port.log");
  }
  {
    Process p({exe("ground_station/ground_station"), "--domain", "101", "serve", "--port", "0", "--bind", "203.0.113.7"},
              dir + "/bind.log");
    EXPECT_EQ(p.wait(20.0), 2) << read_text(dir + "/bind.log");
    EXPECT_NE(read_text(dir + "/bind.log").find("cannot listen on 203.0.113.7"), std::string::npos) << read_text(dir + "/bind.log");
  }
  {
    Process p({exe("ground_station/ground_station"), "--domain", "101", "serve", "--port", "0", "--bind", "0.0.0.0"}, dir + "/all.log");
    ASSERT_TRUE(wait_for_text(dir + "/all.log", "dashboard: http://", 20.0)) << read_text(dir + "/all.log");
    EXPECT_NE(read_text(dir + "/all.log").find("WARNING: serving on 0.0.0.0"), std::string::npos) << read_text(dir + "/all.log");
    p.signal(SIGTERM);
    EXPECT_EQ(p.wait(10.0), 0);
  }
}

}  // namespace
}  // namespace swarm::test
