// summary.json as written by the recorder (ground_station/recorder.cpp): valid
// JSON whatever the strings in it hold, numbers that read back exactly.
#include <gtest/gtest.h>

#include <cmath>

#include <nlohmann/json.hpp>

#include "ground_station/recorder.hpp"

namespace swarm {
namespace {

RunSummary example_summary() {
  RunSummary s;
  s.scenario = "delta \"quoted\", back\\slash\nnew line";
  s.clock = "lockstep";
  s.end_reason = "settled";
  s.end_time = 65.97;
  // Through RunStatistics as the recorder feeds it: above 0.1 m at t = 0
  // and 1/3 s, settled (hold 0) at 65.97 s.
  static_cast<RunStatistics&>(s) = RunStatistics(0.05, 0.0);
  s.settle.thresholds = {0.1, 1e300};
  FormationMetrics far, near;
  far.max_error = 0.2;
  near.max_error = 0.01;
  s.update(0.0, far);
  s.update(1.0 / 3.0, far);
  s.update(65.97, near);
  s.final_goal = Vec2(3.0, 2.0);
  s.final_positions = {{1, Eigen::Vector3d(3.0, 2.0, 1.0)}};
  return s;
}

// The scenario name was pasted between quotes unescaped, so a name
// with a quote made summary.json unreadable (or added keys).
TEST(RunSummaryJson, EscapesStringsAndStaysParseable) {
  const RunSummary s = example_summary();
  nlohmann::json j;
  ASSERT_NO_THROW(j = nlohmann::json::parse(summary_json(s))) << summary_json(s);
  EXPECT_EQ(j["scenario"].get<std::string>(), s.scenario);
  EXPECT_EQ(j["end_reason"].get<std::string>(), "settled");
  EXPECT_EQ(j.size(), nlohmann::json::parse(summary_json(RunSummary{})).size()) << "no key may come from a string";
}

TEST(RunSummaryJson, NumbersReadBackExactlyAndNonFiniteIsNull) {
  const RunSummary s = example_summary();
  const auto j = nlohmann::json::parse(summary_json(s));
  EXPECT_EQ(j["settle_time_0.1_s"].get<double>(), 1.0 / 3.0);
  EXPECT_EQ(j["settle_time_0.05_s"].get<double>(), 0.0) << "never exceeded: the first sample's time";
  EXPECT_EQ(j["settled_at_s"].get<double>(), 65.97);
  EXPECT_EQ(j["goal"][0].get<double>(), 3.0);
  EXPECT_EQ(j["final_positions"]["1"][2].get<double>(), 1.0);
  EXPECT_TRUE(j["min_obstacle_clearance_m"].is_null()) << "1e9 means no obstacle";
  EXPECT_TRUE(j["goal_error_m"].is_null()) << "NaN: no goal";
  EXPECT_TRUE(nlohmann::json::parse(summary_json(RunSummary{}))["settled_at_s"].is_null()) << "never settled";
}

// One meaning for both paths: settled, broken, settled again.
// The first and the latest settle time are separate fields; "settled" is
// the verdict at the end.
TEST(RunSummaryJson, FirstAndLatestSettleTimesAreSeparate) {
  RunSummary s;
  static_cast<RunStatistics&>(s) = RunStatistics(0.05, 1.0);
  FormationMetrics near, far;
  near.max_error = 0.01;
  far.max_error = 0.5;
  for (double t : {0.0, 0.5, 1.0, 1.5}) s.update(t, near);   // settled at 1.0 (held 1 s)
  for (double t : {2.0, 2.5}) s.update(t, far);              // broken
  for (double t : {3.0, 3.5, 4.0, 4.5}) s.update(t, near);   // settled again at 4.0
  auto j = nlohmann::json::parse(summary_json(s));
  EXPECT_TRUE(j["settled"].get<bool>());
  EXPECT_EQ(j["first_settled_at_s"].get<double>(), 1.0);
  EXPECT_EQ(j["settled_at_s"].get<double>(), 4.0);
  EXPECT_EQ(j["times_settled"].get<int>(), 2);
  EXPECT_EQ(j["settle_time_0.05_s"].get<double>(), 2.5) << "the last time the error exceeded 0.05 m";
  s.update(5.0, far);
  j = nlohmann::json::parse(summary_json(s));
  EXPECT_FALSE(j["settled"].get<bool>()) << "not settled at the end";
  EXPECT_EQ(j["settled_at_s"].get<double>(), 4.0) << "the latest settle stays recorded";
  EXPECT_EQ(j["first_settled_at_s"].get<double>(), 1.0);
  EXPECT_TRUE(j["settle_time_0.05_s"].is_null()) << "above 0.05 m at the last state: never settled within it";
}

// A run that never settles: its settle times are null, not its end time.
TEST(RunSummaryJson, UnsettledRunHasNullSettleTimes) {
  RunSummary s;
  static_cast<RunStatistics&>(s) = RunStatistics(0.05, 3.0);
  FormationMetrics far;
  far.max_error = 0.4;
  for (double t = 0.0; t <= 12.0 + 1e-9; t += 0.5) s.update(t, far);
  s.end_time = 12.0;
  const auto j = nlohmann::json::parse(summary_json(s));
  EXPECT_TRUE(j["settle_time_0.1_s"].is_null()) << j["settle_time_0.1_s"];
  EXPECT_TRUE(j["settle_time_0.05_s"].is_null()) << j["settle_time_0.05_s"];
  EXPECT_FALSE(j["settled"].get<bool>());
  EXPECT_NE(summary_table(s).find("settle time (0.10 m)         never"), std::string::npos) << summary_table(s);
}

// The pace keys say they cover the recorded span (sim_stats.json's cover the
// simulator's whole run, docs/run_directory.md).
TEST(RunSummaryJson, PaceKeysNameTheRecordedSpan) {
  RunSummary s;
  s.real_time_factor = 0.9;
  s.real_time_factor_min_1s = 0.5;
  s.late_ticks = 3;
  s.slow_windows = 1;
  const auto j = nlohmann::json::parse(summary_json(s));
  EXPECT_EQ(j["recorded_real_time_factor"].get<double>(), 0.9);
  EXPECT_EQ(j["recorded_real_time_factor_min_1s"].get<double>(), 0.5);
  EXPECT_EQ(j["recorded_late_ticks"].get<int>(), 3);
  EXPECT_EQ(j["recorded_slow_windows"].get<int>(), 1);
  for (const char* key : {"real_time_factor", "real_time_factor_min_1s", "late_ticks", "slow_windows"})
    EXPECT_FALSE(j.contains(key)) << key << ": sim_stats.json's name for the whole run";
  EXPECT_TRUE(j["provenance"]["commit"].is_string()) << "process/provenance.hpp";
}

}  // namespace
}  // namespace swarm
