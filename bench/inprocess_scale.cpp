// inprocess_scale: CPU per vehicle-tick of the in-process runner (the whole
// swarm's per-tick work: physics, collisions, metrics, every agent's law) for
// scenarios of growing size, the figure of docs/performance.md "Per-tick cost
// at scale". Each scenario flies `--seconds` simulated seconds `--repeats`
// times; the line gives the median and the spread of the thread's CPU time per
// vehicle-tick over whole ticks (the set-up before the first is left out), and a checksum of the final states and events, so that two
// builds (before and after a change) can be compared for identical results.
// Scenarios: bench/make_grid_scenarios.py --counts 10,30,100,250,1000 --directory DIR.
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <ctime>
#include <iomanip>
#include <iostream>
#include <vector>

#include <CLI/CLI.hpp>

#include "core/inprocess_run.hpp"
#include "core/scenario.hpp"

namespace {

double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// FNV-1a over the bytes of the final true states and of every event.
std::uint64_t checksum(const swarm::RunResult& r) {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&h](const void* data, std::size_t size) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < size; ++i) h = (h ^ p[i]) * 1099511628211ull;
  };
  for (const auto& v : r.final_vehicles) {
    mix(&v.id, sizeof v.id);
    mix(v.state.position.data(), 3 * sizeof(double));
    mix(v.state.velocity.data(), 3 * sizeof(double));
  }
  for (const auto& e : r.events) {
    const int kind = static_cast<int>(e.kind);
    mix(&kind, sizeof kind);
    mix(&e.vehicle, sizeof e.vehicle);
    mix(&e.other, sizeof e.other);
    mix(&e.time, sizeof e.time);
  }
  return h;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"inprocess_scale: CPU microseconds per vehicle-tick of the in-process runner, per scenario "
               "(median of --repeats runs of --seconds simulated seconds), with a checksum of the results"};
  std::vector<std::string> paths;
  double seconds = 3.0;
  int repeats = 3;
  app.add_option("scenarios", paths, "scenario YAML files (bench/make_grid_scenarios.py --counts ... --directory DIR)")->required();
  app.add_option("--seconds", seconds, "simulated seconds per run (default 3)")->check(CLI::PositiveNumber);
  app.add_option("--repeats", repeats, "runs per scenario; the median is printed (default 3)")->check(CLI::Range(1, 99));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  std::cout << "scenario vehicles ticks cpu_us_per_vehicle_tick(median) min max collisions checksum\n";
  for (const auto& path : paths) {
    swarm::Scenario sc;
    try {
      sc = swarm::load_scenario(path);
    } catch (const std::exception& e) {
      std::cerr << "inprocess_scale: " << path << ": " << e.what() << "\n";
      return 2;
    }
    swarm::InProcessOptions opt;
    opt.duration_s = seconds;
    opt.record_every_ticks = 0;
    std::vector<double> per_vehicle_tick;
    std::uint64_t sum = 0, ticks = 0;
    int collisions = 0;
    for (int k = 0; k < repeats; ++k) {
      // From the first tick's metrics to the last's: whole ticks only, without
      // the set-up before them (the formation's slot assignment and each
      // vehicle's local formation, done once per formation).
      double first_cpu = 0, last_cpu = 0;
      std::uint64_t seen = 0;
      opt.on_tick = [&](double, const swarm::FormationMetrics&) {
        last_cpu = thread_cpu_seconds();
        if (seen++ == 0) first_cpu = last_cpu;
      };
      const swarm::RunResult r = swarm::run_in_process(sc, opt);
      ticks = seen - 1;
      per_vehicle_tick.push_back(1e6 * (last_cpu - first_cpu) / static_cast<double>(ticks * sc.vehicles.size()));
      sum = checksum(r);
      collisions = static_cast<int>(std::count_if(r.events.begin(), r.events.end(), [](const swarm::WorldEvent& e) {
        return e.kind == swarm::WorldEventKind::kCollisionVehicles;
      }));
    }
    std::vector<double> sorted = per_vehicle_tick;
    std::sort(sorted.begin(), sorted.end());
    std::cout << sc.name << " " << sc.vehicles.size() << " " << ticks << " " << std::fixed << std::setprecision(2)
              << sorted[sorted.size() / 2] << " " << sorted.front() << " " << sorted.back() << " " << collisions << " "
              << std::hex << sum << std::dec << std::endl;
  }
  return 0;
}
