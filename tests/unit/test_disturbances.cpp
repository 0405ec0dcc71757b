// Disturbances of the simulated world (core/world.hpp): wind, gusts and state
// noise are seeded, so the same seed flies the same trajectory; a steady wind
// pushes a hovering vehicle off its goal and makes it hold a tilt against it.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/inprocess_run.hpp"
#include "core/scenario.hpp"
#include "core/world.hpp"

namespace swarm {
namespace {

Scenario wind_scenario() { return load_scenario(std::string(SWARM_SOURCE_DIR) + "/deploy/scenarios/paper_delta_wind.yaml"); }

RunResult fly(const Scenario& s, double duration_s) {
  InProcessOptions o;
  o.duration_s = duration_s;
  o.record_every_ticks = 10;
  return run_in_process(s, o);
}

TEST(Disturbances, WindScenarioParsesEveryField) {
  const Scenario s = wind_scenario();
  const Disturbances& d = s.world.disturbances;
  EXPECT_DOUBLE_EQ(d.wind_acceleration.x(), 0.1);
  EXPECT_DOUBLE_EQ(d.wind_acceleration.y(), 0.05);
  EXPECT_DOUBLE_EQ(d.gust_stddev, 0.05);
  EXPECT_DOUBLE_EQ(d.gust_time_constant, 2.0);
  EXPECT_DOUBLE_EQ(d.position_noise_stddev, 0.01);
  EXPECT_DOUBLE_EQ(d.velocity_noise_stddev, 0.01);
  EXPECT_EQ(d.seed, 7u);
  EXPECT_TRUE(d.any());
}

// Found by fuzz/fuzz_scenario: 1e30 was an undefined double -> uint64 cast, 1.5 became 1.
TEST(Disturbances, SeedMustBeAWholeNumberADoubleHoldsExactly) {
  const std::string base = "vehicles: [{id: 1, position: [0, 0]}]\nformation: {distances: [[0]]}\n";
  for (const char* bad : {"1.5", "1e30", "18446744073709551616", "-1"}) {
    try {
      parse_scenario(base + "disturbances: {seed: " + bad + "}\n");
      ADD_FAILURE() << "seed " << bad << " accepted";
    } catch (const ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find("disturbances.seed"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(parse_scenario(base + "disturbances: {seed: 9007199254740992}\n").world.disturbances.seed,
            9007199254740992ull);
  EXPECT_EQ(parse_scenario(base + "disturbances: {seed: 0}\n").world.disturbances.seed, 0u);
}

TEST(Disturbances, SameSeedSameTrajectoryOtherSeedAnother) {
  const Scenario s = wind_scenario();
  const RunResult a = fly(s, 10.0);
  const RunResult b = fly(s, 10.0);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  ASSERT_GT(a.samples.size(), 90u);
  for (std::size_t k = 0; k < a.samples.size(); ++k) {
    ASSERT_EQ(a.samples[k].vehicles.size(), b.samples[k].vehicles.size());
    for (std::size_t i = 0; i < a.samples[k].vehicles.size(); ++i) {
      // Bit for bit: the noise and the gusts come from the seeded world RNG only.
      ASSERT_EQ(a.samples[k].vehicles[i].state.position, b.samples[k].vehicles[i].state.position) << "sample " << k;
      ASSERT_EQ(a.samples[k].vehicles[i].state.velocity, b.samples[k].vehicles[i].state.velocity) << "sample " << k;
    }
  }
  Scenario other = s;
  other.world.disturbances.seed = 8;
  const RunResult c = fly(other, 10.0);
  ASSERT_EQ(c.samples.size(), a.samples.size());
  double largest_difference = 0;
  for (std::size_t i = 0; i < a.samples.back().vehicles.size(); ++i)
    largest_difference = std::max(largest_difference, (a.samples.back().vehicles[i].state.position -
                                                       c.samples.back().vehicles[i].state.position).norm());
  EXPECT_GT(largest_difference, 1e-4) << "another seed must give other gusts and noise";
}

TEST(Disturbances, NoiseChangesWhatIsPublishedNotTheTruth) {
  Scenario s = wind_scenario();
  s.world.disturbances = Disturbances{};
  s.world.disturbances.position_noise_stddev = 0.05;
  WorldState w = make_world({{1, s.vehicles.front().initial}}, s.world);
  const QuadState truth = w.vehicles[0].state;
  double sum_sq = 0;
  const int n = 2000;
  for (int k = 0; k < n; ++k) {
    const QuadState m = measured_state(w, w.vehicles[0], s.world);
    sum_sq += (m.position - truth.position).squaredNorm();
    EXPECT_EQ(w.vehicles[0].state.position, truth.position);
  }
  EXPECT_NEAR(std::sqrt(sum_sq / (3.0 * n)), 0.05, 0.005);  // per-axis std
}

// One vehicle holding a goal: with a steady wind of a along +x it settles
// downwind of the goal, pitched against the wind so that g tan(theta) = -a
// (eq. 2 with psi = phi = 0: x'' = (u/m) sin(theta), u cos(theta) = m g).
TEST(Disturbances, SteadyWindShiftsTheHoverAndNeedsTilt) {
  const std::string text = R"(
name: hover_in_wind
world: {limits: {x: [-20, 20], y: [-20, 20], z: [0, 20]}}
vehicles: [{id: 1, position: [0, 0, 1]}]
formation: {distances: [[0]], gains: {k: 1.4, b: 3.0}}
goal: {x: 0, y: 0}
controller:
  nested_saturation: {gains: [3.0, 0.9, 0.75, 0.7], bounds: [0.8, 0.6, 0.3, 0.15]}
)";
  Scenario calm = parse_scenario(text);
  Scenario windy = calm;
  const double a = 0.3;  // m/s^2
  windy.world.disturbances.wind_acceleration = {a, 0.0};
  const RunResult r_calm = fly(calm, 60.0);
  const RunResult r_wind = fly(windy, 60.0);
  const QuadState& c = r_calm.samples.back().vehicles.front().state;
  const QuadState& w = r_wind.samples.back().vehicles.front().state;
  EXPECT_NEAR(c.position.x(), 0.0, 1e-3);
  EXPECT_NEAR(c.euler.y(), 0.0, 1e-4);
  // Downwind of the goal (no integral action in the law: a steady offset)...
  EXPECT_GT(w.position.x(), 0.02) << "wind along +x must push the vehicle downwind";
  EXPECT_NEAR(w.position.y(), 0.0, 1e-3);
  EXPECT_NEAR(w.position.z(), 1.0, 0.01) << "the altitude law compensates the tilt";
  // ...at rest, pitched against the wind.
  EXPECT_LT(w.velocity.head<2>().norm(), 1e-3);
  EXPECT_NEAR(w.euler.y(), std::atan(-a / 9.81), 2e-3);
  EXPECT_NEAR(w.euler.x(), 0.0, 1e-4);
}

}  // namespace
}  // namespace swarm
