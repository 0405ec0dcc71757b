// The dashboard under DDS Security (label security, DDS domain 105): with the
// observer's credentials `ground_station serve` shows the swarm but its
// controls are disabled with the reason and every change is refused (403);
// with the ground station's, a change from the API is applied and the
// observer's server sees its new revision.
#include <gtest/gtest.h>

#include <cstdlib>

#include "tests/integration/dashboard_harness.hpp"

namespace swarm::test {
namespace {

using nlohmann::json;

TEST(SecurityDashboard, ObserverCredentialsAreReadOnlyAndSayWhy) {
  const std::string dir = scratch_dir("security_dashboard");
  const std::string pki = dir + "/pki";
  const std::string cmd = "SWARM_BUILD_DIR='" + build_dir() + "' '" + source_dir() + "/deploy/make_pki.sh' '" +
                          scenario("paper_delta.yaml") + "' '" + pki + "' > '" + dir + "/make_pki.log' 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << read_text(dir + "/make_pki.log");

  Swarm swarm(dir, 105, scenario("paper_delta.yaml"));
  swarm.start_sim({"--clock", "realtime", "--duration", "240", "--security", pki + "/sim_world"});
  for (int id : {1, 2, 3}) swarm.start_agent(id, {"--security", pki + "/agent_" + std::to_string(id)});
  Dashboard observer(dir, 105, {"--security", pki + "/observer"}, "observer");
  Dashboard station(dir, 105, {"--security", pki + "/ground_station"}, "station");
  ASSERT_GT(observer.port, 0) << read_text(observer.log);
  ASSERT_GT(station.port, 0) << read_text(station.log);

  // The observer reads everything (authenticated, its permissions grant the reads).
  json s = observer.wait_state([](const json& j) { return j["vehicles"].size() == 3 && j["world_known"] == true; }, 120.0);
  ASSERT_FALSE(s.is_null()) << read_text(observer.log);
  EXPECT_FALSE(s["controls"]["enabled"].get<bool>());
  const std::string reason = s["controls"]["reason"];
  EXPECT_NE(reason.find("read-only: not permitted to publish swarm/mission/"), std::string::npos) << reason;
  httplib::Client obs_http("127.0.0.1", observer.port);
  obs_http.set_read_timeout(30, 0);
  auto r = obs_http.Post("/api/goal", R"({"x": 1, "y": 1})", "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 403);
  EXPECT_NE(json::parse(r->body)["error"].get<std::string>().find("read-only"), std::string::npos) << r->body;

  // The ground station's credentials may steer; the observer sees the change.
  ASSERT_FALSE(station.wait_state([](const json& j) { return j["vehicles"].size() == 3 && j["controls"]["enabled"] == true; }, 120.0)
                   .is_null()) << read_text(station.log);
  httplib::Client gs_http("127.0.0.1", station.port);
  gs_http.set_read_timeout(30, 0);
  r = gs_http.Post("/api/goal", R"({"x": 1, "y": 1})", "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200) << r->body;
  s = observer.wait_state([](const json& j) { return j["mission"].is_object() && j["mission"]["revisions"]["goal"] == 2; }, 60.0);
  ASSERT_FALSE(s.is_null()) << "the observer's server never saw goal revision 2";
  EXPECT_EQ(s["mission"]["goal"], json::parse("[1.0, 1.0]"));
}

}  // namespace
}  // namespace swarm::test
