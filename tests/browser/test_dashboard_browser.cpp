// The dashboard in a real browser (label browser): Debian's chromium,
// headless, driven by puppeteer-core (tests/browser/dashboard_browser.cjs)
// against a flying swarm; what the page did is checked in the recorder's
// files; and the page at swarm size (256 vehicles), where it must draw what
// it receives or thin what it draws and say so. Skipped, with the reason,
// when chromium, node or puppeteer-core is missing (deploy/setup_browser.sh
// installs them). DDS domains 104 and 107.
#include <gtest/gtest.h>

#include <csignal>

#include <cstdlib>
#include <filesystem>

#include "dashboard_harness.hpp"
#include "process_harness.hpp"

namespace swarm::test {
namespace {

std::string npm_dir() {
  if (const char* d = std::getenv("SWARM_NPM_DIR"); d && *d) return d;
  const char* home = std::getenv("HOME");
  return std::string(home && *home ? home : "/root") + "/.cache/quadswarm/npm";
}

std::string find_node() {
  for (const char* p : {"/usr/bin/node", "/usr/bin/nodejs", "/usr/local/bin/node"})
    if (std::filesystem::exists(p)) return p;
  return "";
}

// Why the browser tier cannot run here ("" when it can).
std::string missing_browser_tools() {
  const std::string chromium = std::getenv("SWARM_CHROMIUM") ? std::getenv("SWARM_CHROMIUM") : "/usr/bin/chromium";
  if (!std::filesystem::exists(chromium)) return "no chromium at " + chromium + " (apt-get install chromium; deploy/setup.sh)";
  if (find_node().empty()) return "no node (apt-get install nodejs npm; deploy/setup.sh)";
  if (!std::filesystem::exists(npm_dir() + "/node_modules/puppeteer-core/package.json"))
    return "no puppeteer-core in " + npm_dir() + " (deploy/setup_browser.sh installs it)";
  return "";
}

// The printed JSON line of a browser script (its last line starting with '{').
nlohmann::json script_result(const std::string& text) {
  return nlohmann::json::parse(text.substr(text.rfind("\n{") == std::string::npos ? 0 : text.rfind("\n{") + 1));
}

TEST(DashboardBrowser, PageShowsTheSwarmAndSteersIt) {
  if (const std::string why = missing_browser_tools(); !why.empty()) GTEST_SKIP() << why;
  const std::string node = find_node();

  const std::string dir = scratch_dir("dashboard_browser");
  Swarm swarm(dir, 104, scenario("paper_delta.yaml"));
  const std::string run = dir + "/run";
  Dashboard dash(dir, 104);
  ASSERT_GT(dash.port, 0) << read_text(dash.log);
  // Realtime, 3 x faster than the wall clock (the agents too, 300 Hz: the
  // control rate stays 100 per simulated second): a page acts in wall time,
  // and lockstep (17 x here) settles before the page has loaded. 150 s of
  // simulated time are about 50 s of wall time; a slower machine slips the
  // simulated clock, and every check below is in simulated time.
  swarm.start_sim({"--clock", "realtime", "--realtime-factor", "3", "--duration", "3000"});
  for (int id : {1, 2, 3}) swarm.start_agent(id, {"--rate", "300"});
  // The recorder runs until the page's changes have been flown (below): a
  // browser starting slowly beside a CPU hog clicked after a fixed 150 s.
  swarm.start_recorder(run, {"--duration", "3000", "--quiet"});

  const std::string shot = dir + "/dashboard.png";
  const std::string out = dir + "/browser.out";
  // The browser above normal work (nice -10 where permitted, as root in CI;
  // otherwise nice only warns): beside a CPU hog a software-rendering
  // chromium at the hog's priority fell behind its own 25 states/s and
  // handled the test's clicks tens of seconds late. What is tested is the
  // page, not how a starved browser copes.
  Process browser({"/usr/bin/nice", "-n", "-10", node, source_dir() + "/tests/browser/dashboard_browser.cjs", dash.url(), shot}, out);
  const int code = browser.wait(240.0);
  const std::string text = read_text(out);
  ASSERT_EQ(code, 0) << text << "\n" << read_text(dash.log);
  const auto result = script_result(text);
  EXPECT_TRUE(result["failures"].empty()) << text;
  EXPECT_TRUE(std::filesystem::exists(shot));
  EXPECT_GT(std::filesystem::file_size(shot), 10000u);
  std::cout << "page: " << result["updates_per_s"] << " updates/s, " << result["frames_per_s"] << " frames/s; screenshot " << shot << "\n";
  const double gx = result["goal_clicked"]["x"], gy = result["goal_clicked"]["y"];

  // The click's goal reached the swarm: in the recorder's files, 90 simulated
  // seconds after the page was done.
  const double page_done_at = last_state_time(run);
  ASSERT_TRUE(wait_for_sim_time(run, page_done_at + 90.0, 240.0)) << read_text(dir + "/sim_world.log");
  swarm.recorder->signal(SIGINT);
  ASSERT_EQ(swarm.recorder->wait(30.0), 0) << read_text(dir + "/ground_station.log");
  const auto summary = read_json(run + "/summary.json");
  // The click's inverse transform lands within a few mm of the aimed point.
  EXPECT_NEAR(summary["goal"][0].get<double>(), gx, 0.05) << summary.dump();
  EXPECT_NEAR(summary["goal"][1].get<double>(), gy, 0.05);
  EXPECT_LT(summary["goal_error_m"].get<double>(), 0.1) << "the swarm did not fly to the clicked goal";
  const std::string mission_csv = read_text(run + "/mission.csv");
  EXPECT_NE(mission_csv.find(",goal,2,"), std::string::npos) << mission_csv;
  EXPECT_NE(mission_csv.find(",0.4,"), std::string::npos) << "the page's obstacle is not in mission.csv:\n" << mission_csv;
  dash.process->signal(SIGINT);
  EXPECT_EQ(dash.process->wait(10.0), 0) << read_text(dash.log);
}

// 256 vehicles in realtime (tests/browser/grid_256.yaml, written by
// bench/make_grid_scenarios.py --counts 256; agents in two processes of 128):
// the page draws all of them and draws what it receives, or thins and says
// so; throttled 20x it thins and says so; keeping up again it thins less
// (tests/browser/dashboard_scale.cjs). Every check is on the page's own
// counters, so a loaded machine moves the figures, not the verdict. About 90 s.
TEST(DashboardBrowser, KeepsUpAtSwarmSizeOrSaysItThins) {
  if (const std::string why = missing_browser_tools(); !why.empty()) GTEST_SKIP() << why;
  const std::string dir = scratch_dir("dashboard_scale");
  const int domain = 107;
  Swarm swarm(dir, domain, source_dir() + "/tests/browser/grid_256.yaml");
  Dashboard dash(dir, domain);
  ASSERT_GT(dash.port, 0) << read_text(dash.log);
  swarm.start_sim({"--clock", "realtime", "--duration", "3000"});
  for (const char* ids : {"1-128", "129-256"})
    swarm.agents.push_back(std::make_unique<Process>(
        std::vector<std::string>{exe("agents/agent"), swarm.scenario_path, "--ids", ids, "--domain", std::to_string(domain)},
        dir + "/agents_" + ids + ".log"));

  const std::string out = dir + "/browser.out";
  // Above normal work where permitted, as the test above: what is tested is
  // the page's judgement of its own rate, not how a starved browser copes.
  Process browser({"/usr/bin/nice", "-n", "-10", find_node(), source_dir() + "/tests/browser/dashboard_scale.cjs", dash.url(), "256"}, out);
  const int code = browser.wait(400.0);
  const std::string text = read_text(out);
  ASSERT_EQ(code, 0) << text << "\n" << read_text(dash.log);
  const auto result = script_result(text);
  EXPECT_TRUE(result["failures"].empty()) << text;
  std::cout << "page at 256 vehicles: drew " << result["drawn_share"] << " of the new states it received\n";
  dash.process->signal(SIGINT);
  EXPECT_EQ(dash.process->wait(10.0), 0) << read_text(dash.log);
}

}  // namespace
}  // namespace swarm::test
