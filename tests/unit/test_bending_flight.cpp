// Closed loop, in process: a 10-vehicle dense line started bent across
// itself straightens exponentially with the bending term
// (core/formation_bending.hpp) and only algebraically without it: eq. (16)'s
// distances change by O(e^2) for an offset e across a straight row.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "core/inprocess_run.hpp"
#include "core/scenario.hpp"

namespace swarm {
namespace {

// Vehicle i (1..10) at x = -2 (i - 1), y = amplitude sin(pi (i - 1) / 9):
// every pair distance is near its desired value, the row is bent by up to
// `amplitude`. The leader starts at the goal.
std::string bent_line(bool bending, double amplitude) {
  std::ostringstream y;
  y << "name: bent_line\nworld:\n  limits: {x: [-40, 20], y: [-20, 20], z: [0, 20]}\nvehicles:\n";
  for (int i = 0; i < 10; ++i)
    y << "  - {id: " << i + 1 << ", position: [" << -2.0 * i << ", " << amplitude * std::sin(M_PI * i / 9.0)
      << ", 1.0]}\n";
  y << "formation: {name: line, leader: 1, shape: line, spacing: 2.0, density: dense}\n"
    << "goal: {x: 0.0, y: 0.0}\n"
    << "controller: {bending: {enabled: " << (bending ? "true" : "false") << "}}\n"
    << "run: {duration_s: 180}\n";
  return y.str();
}

// Largest distance of a vehicle from the line through the two ends (m), per sample time.
std::map<double, double> bend_over_time(bool bending) {
  const Scenario sc = parse_scenario(bent_line(bending, 0.8), "bent_line");
  InProcessOptions opt;
  opt.record_every_ticks = 100;
  const RunResult r = run_in_process(sc, opt);
  std::map<double, double> bend;
  for (const auto& s : r.samples) {
    std::map<VehicleId, Vec2> p;
    for (const auto& v : s.vehicles) p[v.id] = v.state.position.head<2>();
    const Vec2 u = (p[10] - p[1]).normalized();
    double worst = 0;
    for (const auto& [id, q] : p) {
      const Vec2 d = q - p[1];
      worst = std::max(worst, std::abs(d.x() * u.y() - d.y() * u.x()));
    }
    bend[s.time] = worst;
  }
  return bend;
}

double at(const std::map<double, double>& series, double t) { return series.lower_bound(t - 1e-6)->second; }
double rate(const std::map<double, double>& b, double t1, double t2) { return std::log(at(b, t1) / at(b, t2)) / (t2 - t1); }

TEST(BendingFlight, ABentTenVehicleLineStraightensExponentiallyWithTheTermAndSlowlyWithout) {
  const auto with = bend_over_time(true), without = bend_over_time(false);
  const double early_with = rate(with, 20, 60), late_with = rate(with, 60, 100);
  const double early_without = rate(without, 20, 60), late_without = rate(without, 60, 100);
  std::printf("bend at 20/60/100/180 s: with %.4f %.4f %.4f %.4f m, without %.4f %.4f %.4f %.4f m\n", at(with, 20),
              at(with, 60), at(with, 100), at(with, 180), at(without, 20), at(without, 60), at(without, 100),
              at(without, 180));
  std::printf("decay rate 20-60 s / 60-100 s: with %.4f / %.4f 1/s, without %.4f / %.4f 1/s\n", early_with, late_with,
              early_without, late_without);
  ::testing::Test::RecordProperty("decay_rate_with_per_s", std::to_string(late_with));
  ::testing::Test::RecordProperty("decay_rate_without_per_s", std::to_string(late_without));
  EXPECT_GT(late_with, 0.6 * early_with) << "exponential: the rate holds as the bend shrinks";
  EXPECT_LT(at(with, 180), 0.01);
  EXPECT_GT(late_with, 3 * late_without);
  EXPECT_GT(at(without, 180), 5 * at(with, 180));
}

}  // namespace
}  // namespace swarm
