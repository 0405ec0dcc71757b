// The safety campaign (docs/safety.md): random seeded missions flown in
// process, judged for collisions, obstacle entries, separation and settling.
//   safety_campaign --missions 200 --out runs/campaign
//   safety_campaign --replay 17 > mission_17.yaml   (then deploy/run_swarm.sh mission_17.yaml)
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <thread>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "core/campaign.hpp"

namespace fs = std::filesystem;
using swarm::MissionOutcome;
using swarm::MissionSpec;

namespace {

std::string fixed(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f", value);
  return text;
}


struct Row {
  MissionSpec spec;
  MissionOutcome outcome;
  std::string error;  // a mission that could not be flown (must not happen)
};

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

std::string size_band(std::size_t n) { return n < 10 ? "3-9" : n < 20 ? "10-19" : "20-30"; }

void write_table(std::ostream& md, const std::vector<Row>& rows, const std::function<std::string(const Row&)>& key,
                 const std::string& title) {
  std::map<std::string, std::vector<const Row*>> cells;
  for (const Row& r : rows) cells[key(r)].push_back(&r);
  md << "| " << title << " | missions | collisions | obstacle entries | min separation (m) | min clearance (m) | settled | median settle (s) |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  for (const auto& [name, cell] : cells) {
    std::size_t collisions = 0, entries = 0, settled = 0;
    double min_sep = 1e9, min_clear = 1e9;
    std::vector<double> settle;
    for (const Row* r : cell) {
      collisions += r->outcome.vehicle_collisions;
      entries += r->outcome.obstacle_entries;
      min_sep = std::min(min_sep, r->outcome.min_separation);
      min_clear = std::min(min_clear, r->outcome.min_obstacle_clearance);
      if (r->outcome.settled) {
        ++settled;
        settle.push_back(r->outcome.settle_after_last_change_s);
      }
    }
    char line[512];
    std::snprintf(line, sizeof line, "| %s | %zu | %zu | %zu | %.3f | %s | %zu (%.0f %%) | %.1f |\n", name.c_str(), cell.size(),
                  collisions, entries, min_sep, min_clear > 1e8 ? "-" : std::to_string(min_clear).substr(0, 5).c_str(),
                  settled, 100.0 * settled / cell.size(), median(settle));
    md << line;
  }
  md << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Safety campaign: random seeded swarm missions (shape, size, density, obstacles in the path, goal and "
               "formation changes) flown in process and judged for collisions, obstacle entries and settling."};
  std::size_t missions = 200;
  std::uint64_t first_seed = 1;
  unsigned jobs = std::max(1u, std::min(2u, std::thread::hardware_concurrency()));
  std::string out_dir;
  std::string scenarios_dir;
  std::int64_t replay = -1;
  std::string scenario_file;
  double required_settled = 0.95;
  swarm::CampaignRanges ranges;
  std::string law = "paper";
  app.add_option("--law", law, "the control law every mission flies (controller.law, docs/laws.md): paper or flocking "
                 "(the same missions; flocking's lattice side is the mission's spacing)")
      ->capture_default_str()->check(CLI::IsMember({"paper", "flocking"}));
  app.add_option("--missions", missions, "number of missions (seeds first-seed .. first-seed + missions - 1)")->capture_default_str()->check(CLI::Range(1, 100000));
  app.add_option("--first-seed", first_seed, "seed of the first mission")->capture_default_str();
  app.add_option("--jobs", jobs, "missions flown at once (threads)")->capture_default_str()->check(CLI::Range(1, 64));
  app.add_option("--min-vehicles", ranges.min_vehicles, "smallest formation")->capture_default_str()->check(CLI::Range(3, 256));
  app.add_option("--max-vehicles", ranges.max_vehicles, "largest formation")->capture_default_str()->check(CLI::Range(3, 256));
  std::string density = "any";
  app.add_option("--density", density, "dense, sparse or any (a coin flip per mission)")->capture_default_str()->check(CLI::IsMember({"any", "dense", "sparse"}));
  app.add_option("--out", out_dir, "write missions.csv, summary.json and summary.md here");
  app.add_option("--write-scenarios", scenarios_dir, "also write every mission's scenario YAML here (for deploy/run_swarm.sh)");
  app.add_option("--replay", replay, "print the scenario YAML of this seed and exit");
  app.add_option("--scenario", scenario_file, "fly this scenario file in process instead, print its outcome and exit")->check(CLI::ExistingFile);
  app.add_option("--require-settled", required_settled, "fraction of missions that must settle (exit 3 otherwise)")->capture_default_str()->check(CLI::Range(0.0, 1.0));
  CLI11_PARSE(app, argc, argv);
  ranges.density = density == "dense"    ? swarm::CampaignRanges::Density::kDense
                   : density == "sparse" ? swarm::CampaignRanges::Density::kSparse
                                         : swarm::CampaignRanges::Density::kAny;
  if (ranges.min_vehicles > ranges.max_vehicles) {
    std::cerr << "safety_campaign: --min-vehicles must not exceed --max-vehicles\n";
    return 2;
  }
  if (replay >= 0) {
    std::cout << swarm::with_law(swarm::make_mission(static_cast<std::uint64_t>(replay), ranges), law).yaml;
    return 0;
  }
  if (!scenario_file.empty()) {
    MissionSpec spec;
    std::ifstream in(scenario_file);
    spec.yaml.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    try {
      const swarm::Scenario sc = swarm::parse_scenario(spec.yaml, scenario_file);
      for (const auto& e : sc.timeline) spec.last_change_s = std::max(spec.last_change_s, e.time);
      const MissionOutcome o = swarm::fly_mission(spec);
      // No obstacle in the mission: the clearance stays at its 1e9 sentinel.
      const std::string clearance =
          o.min_obstacle_clearance < 1e8 ? std::to_string(o.min_obstacle_clearance) + " m" : std::string("none (no obstacles)");
      std::printf("%s: %zu vehicle collisions, %zu obstacle entries, %zu out of bounds, min separation %.3f m, min "
                  "obstacle clearance %s, %s, final max pair error %.4f m\n",
                  scenario_file.c_str(), o.vehicle_collisions, o.obstacle_entries, o.out_of_bounds, o.min_separation,
                  clearance.c_str(), o.settled ? ("settled " + std::to_string(o.settle_after_last_change_s) + " s after the last change").c_str() : "NOT settled",
                  o.final_max_error);
      return o.vehicle_collisions + o.obstacle_entries == 0 && o.settled ? 0 : 3;
    } catch (const swarm::ScenarioError& e) {
      std::fprintf(stderr, "%s\n", e.what());
      return 2;
    }
  }
  if (!out_dir.empty()) fs::create_directories(out_dir);
  if (!scenarios_dir.empty()) fs::create_directories(scenarios_dir);

  std::vector<Row> rows(missions);
  std::atomic<std::size_t> next{0}, done{0};
  std::mutex print;
  const auto start = std::chrono::steady_clock::now();
  auto worker = [&] {
    for (std::size_t i; (i = next++) < missions;) {
      Row& row = rows[i];
      row.spec = swarm::with_law(swarm::make_mission(first_seed + i, ranges), law);
      const auto t0 = std::chrono::steady_clock::now();
      try {
        row.outcome = swarm::fly_mission(row.spec);
      } catch (const std::exception& e) {
        row.error = e.what();
      }
      row.outcome.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (!scenarios_dir.empty()) std::ofstream(scenarios_dir + "/campaign_" + std::to_string(row.spec.seed) + ".yaml") << row.spec.yaml;
      std::lock_guard<std::mutex> lock(print);
      const auto& o = row.outcome;
      std::printf("[%zu/%zu] seed %llu: %2zu x %-7s %-6s obstacles %zu, changes %zu%s -> %s, min sep %.3f m, %s (%.1f s)\n",
                  ++done, missions, static_cast<unsigned long long>(row.spec.seed), row.spec.vehicles,
                  row.spec.shape.c_str(), row.spec.dense ? "dense" : "sparse", row.spec.obstacles, row.spec.goal_changes,
                  row.spec.formation_change ? " + formation" : "",
                  !row.error.empty() ? ("ERROR " + row.error).c_str()
                  : o.vehicle_collisions + o.obstacle_entries ? "COLLISION"
                                                               : "safe",
                  o.min_separation, o.settled ? ("settled " + std::to_string(static_cast<int>(o.settle_after_last_change_s)) + " s after the last change").c_str()
                            : ("NOT settled (pair error " + fixed(o.final_max_error) + " m, goal error " + fixed(o.final_goal_error) + " m)").c_str(),
                  o.wall_s);
      std::fflush(stdout);
    }
  };
  std::vector<std::thread> pool;
  for (unsigned j = 0; j < jobs; ++j) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  std::size_t collisions = 0, entries = 0, settled = 0, errors = 0;
  double min_sep = 1e9;
  for (const Row& r : rows) {
    collisions += r.outcome.vehicle_collisions;
    entries += r.outcome.obstacle_entries;
    settled += r.outcome.settled ? 1 : 0;
    errors += r.error.empty() ? 0 : 1;
    min_sep = std::min(min_sep, r.outcome.min_separation);
  }
  const double settled_fraction = static_cast<double>(settled) / static_cast<double>(missions);
  const bool ok = collisions == 0 && entries == 0 && errors == 0 && settled_fraction >= required_settled;

  if (!out_dir.empty()) {
    std::ofstream csv(out_dir + "/missions.csv");
    csv << "seed,shape,density,vehicles,spacing_m,obstacles,goal_changes,formation_change,last_change_s,duration_s,"
           "vehicle_collisions,obstacle_entries,out_of_bounds,min_separation_m,min_obstacle_clearance_m,settled,"
           "settle_after_last_change_s,final_max_error_m,wall_s,error,law,rest_after_last_change_s,control_effort,"
           "final_goal_error_m,final_centre_goal_error_m\n";
    for (const Row& r : rows) {
      const auto& s = r.spec;
      const auto& o = r.outcome;
      csv << s.seed << ',' << s.shape << ',' << (s.dense ? "dense" : "sparse") << ',' << s.vehicles << ',' << s.spacing << ','
          << s.obstacles << ',' << s.goal_changes << ',' << (s.formation_change ? 1 : 0) << ',' << s.last_change_s << ','
          << s.duration_s << ',' << o.vehicle_collisions << ',' << o.obstacle_entries << ',' << o.out_of_bounds << ','
          << o.min_separation << ',' << (std::isfinite(o.min_obstacle_clearance) && o.min_obstacle_clearance < 1e8 ? std::to_string(o.min_obstacle_clearance) : "") << ','
          << (o.settled ? 1 : 0) << ',' << o.settle_after_last_change_s << ',' << o.final_max_error << ',' << o.wall_s << ','
          << '"' << r.error << '"' << ',' << law << ',' << o.rest_after_last_change_s << ',' << o.control_effort << ','
          << o.final_goal_error << ',' << o.final_centre_goal_error << '\n';
    }
    nlohmann::json j;
    j["missions"] = missions;
    j["first_seed"] = first_seed;
    j["vehicle_collisions"] = collisions;
    j["obstacle_entries"] = entries;
    j["errors"] = errors;
    j["settled"] = settled;
    j["settled_fraction"] = settled_fraction;
    j["min_separation_m"] = min_sep;
    j["wall_s"] = wall;
    j["targets_met"] = ok;
    nlohmann::json failures = nlohmann::json::array();
    for (const Row& r : rows)
      if (!r.error.empty() || r.outcome.vehicle_collisions || r.outcome.obstacle_entries || !r.outcome.settled)
        failures.push_back({{"seed", r.spec.seed},
                            {"what", !r.error.empty() ? r.error
                                     : (r.outcome.vehicle_collisions || r.outcome.obstacle_entries) ? "collision"
                                                                                                      : "not settled"},
                            {"final_max_error_m", r.outcome.final_max_error}});
    j["failures"] = failures;
    std::ofstream(out_dir + "/summary.json") << j.dump(2) << "\n";
    std::ofstream md(out_dir + "/summary.md");
    md << "Missions " << first_seed << ".." << first_seed + missions - 1 << ": " << collisions << " vehicle collisions, "
       << entries << " obstacle entries, " << settled << " of " << missions << " settled ("
       << static_cast<int>(std::round(100 * settled_fraction)) << " %), closest pair " << min_sep << " m; " << wall
       << " s wall on " << jobs << " threads.\n\n";
    write_table(md, rows, [](const Row& r) { return r.spec.shape + (r.spec.dense ? " dense" : " sparse"); }, "shape");
    write_table(md, rows, [](const Row& r) { return size_band(r.spec.vehicles) + " vehicles"; }, "size");
    write_table(md, rows, [](const Row& r) { return std::to_string(r.spec.obstacles) + " obstacles"; }, "obstacles");
    if (!failures.empty()) {
      md << "Failures (replay: `safety_campaign --replay SEED > m.yaml`):\n\n";
      for (const auto& f : failures)
        md << "- seed " << f["seed"] << ": " << f["what"].get<std::string>() << " (final max pair error "
           << f["final_max_error_m"] << " m)\n";
    }
  }
  std::printf("campaign: %zu missions, %zu vehicle collisions, %zu obstacle entries, %zu errors, %zu settled (%.1f %%), "
              "closest pair %.3f m, %.0f s wall -> %s\n",
              missions, collisions, entries, errors, settled, 100 * settled_fraction, min_sep, wall,
              ok ? "targets met" : "TARGETS MISSED");
  return ok ? 0 : 3;
}
