// sim_world's parts without DDS: the command inbox (admission), the lockstep
// barrier (answer counting, the recorder window, lost and rejoined agents and
// recorders), the realtime pacer (late ticks, slip, bursts, the factor
// windows) and the run statistics file. Each checked against the rule its
// header and idl/swarm.idl state.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <nlohmann/json.hpp>

#include "sim_world/command_inbox.hpp"
#include "sim_world/lockstep_barrier.hpp"
#include "sim_world/realtime_pacer.hpp"
#include "sim_world/run_stats.hpp"

namespace swarm {
namespace {

using Admission = CommandInbox::Admission;

ReceivedCommand command(VehicleId id, std::uint64_t sequence, std::uint64_t tick, double thrust = 5.0) {
  ReceivedCommand c;
  c.vehicle = id;
  c.sequence = sequence;
  c.state_tick = tick;
  c.input.thrust = thrust;
  return c;
}

CommandSender sender_of(std::vector<VehicleId> vehicles) { return CommandSender{false, true, std::move(vehicles), true}; }

// ---- the command inbox

TEST(CommandInbox, AdmitsOnlyFromTheVehiclesPartitionAndOnlyFiniteInputs) {
  CommandInbox inbox({1, 2});
  EXPECT_EQ(inbox.admit(command(7, 1, 0), sender_of({7})), Admission::kNotOurs);
  EXPECT_EQ(inbox.admit(command(1, 1, 0), sender_of({2})), Admission::kForeign);
  EXPECT_EQ(inbox.admit(command(1, 1, 0), CommandSender{}), Admission::kUnverified) << "partitions not known yet";
  EXPECT_EQ(inbox.admit(command(1, 1, 0, std::nan("")), sender_of({1})), Admission::kNonFinite);
  ReceivedCommand inf = command(2, 1, 0);
  inf.input.tau_psi = std::numeric_limits<double>::infinity();
  EXPECT_EQ(inbox.admit(inf, sender_of({1, 2})), Admission::kNonFinite);
  EXPECT_EQ(inbox.refused_foreign(), 1u);
  EXPECT_EQ(inbox.dropped_unverified(), 1u);
  EXPECT_EQ(inbox.refused_non_finite(1), 1u);
  EXPECT_EQ(inbox.refused_non_finite(2), 1u);
  EXPECT_EQ(inbox.received(1), 0u);
  EXPECT_FALSE(inbox.answers(1, 0)) << "nothing refused is held";
  EXPECT_EQ(inbox.admit(command(1, 1, 0), sender_of({1})), Admission::kAccepted);
  EXPECT_EQ(inbox.received(1), 1u);
}

TEST(CommandInbox, NewestAnswerWinsAndALateOlderOneIsIgnored) {
  CommandInbox inbox({1});
  EXPECT_EQ(inbox.admit(command(1, 5, 10, 3.0), sender_of({1})), Admission::kAccepted);
  EXPECT_EQ(inbox.admit(command(1, 4, 9, 9.0), sender_of({1})), Admission::kOlder);
  EXPECT_TRUE(inbox.answers(1, 10));
  EXPECT_FALSE(inbox.answers(1, 9));
  EXPECT_FALSE(inbox.answers(1, 11));
  const auto taken = inbox.take_answer(1, 10);
  ASSERT_TRUE(taken);
  EXPECT_EQ(taken->input.thrust, 3.0);
  EXPECT_FALSE(inbox.take_answer(1, 10)) << "an answer is taken to the world once";
  EXPECT_TRUE(inbox.answers(1, 10)) << "but it still answers the tick (the barrier's count)";
}

TEST(CommandInbox, RealtimeTakesEachNewCommandOnceAndNeverANotCommandingOne) {
  CommandInbox inbox({1});
  EXPECT_FALSE(inbox.take_newest(1)) << "nothing yet";
  inbox.admit(command(1, 1, 0), sender_of({1}));
  EXPECT_TRUE(inbox.take_newest(1));
  EXPECT_FALSE(inbox.take_newest(1)) << "the same sequence number again: nothing new";
  ReceivedCommand hold = command(1, 2, 1);
  hold.not_commanding = true;
  inbox.admit(hold, sender_of({1}));
  EXPECT_FALSE(inbox.take_newest(1));
  inbox.admit(command(1, 3, 2, 7.0), sender_of({1}));
  const auto next = inbox.take_newest(1);
  ASSERT_TRUE(next);
  EXPECT_EQ(next->sequence, 3u);
}

TEST(CommandSenders, AWriterCommandsTheVehiclesOfItsPartitionsOnceDiscoveryHasThem) {
  CommandSenders<int> senders;
  std::map<int, std::vector<VehicleId>> discovered;  // what discovery has told so far, by writer
  auto vehicles_of = [&](int key) -> std::optional<std::vector<VehicleId>> {
    const auto it = discovered.find(key);
    if (it == discovered.end()) return std::nullopt;
    return it->second;
  };
  EXPECT_FALSE(senders.sender(1, false, vehicles_of).resolved) << "a sample before its writer's discovery data";
  discovered[1] = {4};
  discovered[2] = {4, 5};  // a ControlCommand writer in two vehicle partitions commands neither
  discovered[3] = {4, 5};  // a batch writer commands both
  EXPECT_EQ(senders.sender(1, false, vehicles_of).vehicles, std::vector<VehicleId>{4});
  EXPECT_TRUE(senders.sender(2, false, vehicles_of).vehicles.empty());
  EXPECT_EQ(senders.sender(3, true, vehicles_of).vehicles, (std::vector<VehicleId>{4, 5}));
  senders.set_alive(1, false, false);
  EXPECT_EQ(senders.live_vehicles(vehicles_of), (std::vector<VehicleId>{4, 5})) << "writer 1 lost liveliness";
  senders.set_alive(3, false, true);
  EXPECT_TRUE(senders.live_vehicles(vehicles_of).empty());
  senders.set_alive(1, true, false);
  EXPECT_EQ(senders.live_vehicles(vehicles_of), std::vector<VehicleId>{4}) << "regained liveliness";
}

// ---- the lockstep barrier

using Barrier = LockstepBarrier<int>;
constexpr std::uint64_t kWindow = 20;

TEST(LockstepBarrier, ATickWaitsForEveryLiveAgentAndTheLastAnswerWakesOnce) {
  CommandInbox inbox({1, 2, 3});
  Barrier barrier({1, 2, 3}, kWindow);
  barrier.mark_live_writer(1);
  barrier.mark_live_writer(2);  // 3 has no agent: not waited for
  EXPECT_EQ(barrier.without_writer(), std::vector<VehicleId>{3});
  EXPECT_FALSE(barrier.answered(0, inbox));
  EXPECT_EQ(barrier.outstanding(), 2);
  inbox.admit(command(1, 1, 0), sender_of({1}));
  EXPECT_FALSE(barrier.count_agent_answer(1, 0, 0));
  EXPECT_FALSE(barrier.count_agent_answer(1, 0, 0)) << "a duplicate is counted once";
  EXPECT_FALSE(barrier.count_agent_answer(2, 7, 0)) << "an answer to another tick is not counted";
  inbox.admit(command(2, 1, 0), sender_of({2}));
  EXPECT_TRUE(barrier.count_agent_answer(2, 0, 0)) << "the last answer wakes the tick thread";
  EXPECT_EQ(barrier.wakeups_avoided(), 1u);
  EXPECT_TRUE(barrier.answered(0, inbox));
}

TEST(LockstepBarrier, ALostAgentIsNotWaitedForUntilItAnswersAStatePublishedSince) {
  CommandInbox inbox({1, 2});
  Barrier barrier({1, 2}, kWindow);
  barrier.mark_live_writer(1);
  barrier.mark_live_writer(2);
  inbox.admit(command(1, 1, 5), sender_of({1}));
  EXPECT_FALSE(barrier.answered(5, inbox));
  const Barrier::Lost lost = barrier.declare_lost(5, inbox);
  EXPECT_EQ(lost.agents, std::vector<VehicleId>{2});
  EXPECT_EQ(lost.recorders, 0);
  EXPECT_TRUE(barrier.answered(5, inbox));
  EXPECT_FALSE(barrier.rejoins(2, 5)) << "an answer to the tick it was lost at is no return";
  EXPECT_TRUE(barrier.rejoins(2, 6));
  EXPECT_FALSE(barrier.rejoins(2, 7)) << "rejoined once";
  inbox.admit(command(1, 2, 6), sender_of({1}));
  EXPECT_FALSE(barrier.answered(6, inbox)) << "waited for again";
  EXPECT_EQ(barrier.outstanding(), 1);
}

TEST(LockstepBarrier, ARecorderHoldsTheRunOnlyBeyondTheWindowAndIsLostAfterTheTimeout) {
  CommandInbox inbox({1});
  Barrier barrier({1}, kWindow);
  EXPECT_TRUE(barrier.recorder_joined(42, 100));
  EXPECT_FALSE(barrier.recorder_joined(42, 105)) << "already known";
  EXPECT_TRUE(barrier.answered(100 + kWindow, inbox)) << "within the window from its join";
  EXPECT_FALSE(barrier.answered(100 + kWindow + 1, inbox));
  // An ack that brings it within the window again unblocks the tick.
  const auto acked = barrier.recorder_acked(42, 110, 100 + kWindow + 1);
  EXPECT_TRUE(acked.unblocked);
  EXPECT_FALSE(acked.rejoined);
  EXPECT_TRUE(barrier.answered(100 + kWindow + 1, inbox));
  EXPECT_FALSE(barrier.recorder_acked(42, 111, 120).unblocked) << "within the window an ack changes nothing";
  // Silent past the timeout: lost, not waited for, back once within the window.
  const std::uint64_t late = 111 + kWindow + 5;
  EXPECT_FALSE(barrier.answered(late, inbox));
  EXPECT_EQ(barrier.declare_lost(late, inbox).recorders, 1);
  EXPECT_EQ(barrier.recorder_timeouts(), 1u);
  EXPECT_TRUE(barrier.answered(late, inbox));
  EXPECT_FALSE(barrier.recorder_acked(42, 112, late).rejoined) << "still behind the window";
  EXPECT_TRUE(barrier.recorder_acked(42, late, late).rejoined);
  EXPECT_TRUE(barrier.recorder_left(42));
  EXPECT_FALSE(barrier.recorder_left(42));
}

// ---- the realtime pacer

using Clock = RealtimePacer::Clock;
using std::chrono::milliseconds;

TEST(RealtimePacer, ALateTickSlipsTheScheduleAndABurstOfBehindTicksIsCounted) {
  RealtimePacer pacer(0.01, 1.0, true);  // 10 ms wall per tick
  const Clock::time_point t0{};
  pacer.start(t0, 0.0);
  // On time, then three ticks 6 ms behind (more than half a period: a burst
  // of 3), then one 25 ms late (more than a period: the schedule slips).
  pacer.started(pacer.next_deadline());
  for (int i = 0; i < 3; ++i) pacer.started(pacer.next_deadline() + milliseconds(6));
  EXPECT_EQ(pacer.late_ticks(), 0u);
  EXPECT_EQ(pacer.longest_burst(), 3u);
  const Clock::time_point deadline = pacer.next_deadline();
  pacer.started(deadline + milliseconds(25));
  EXPECT_EQ(pacer.late_ticks(), 1u);
  EXPECT_NEAR(pacer.slipped_s(), 0.025, 1e-9);
  EXPECT_EQ(pacer.next_deadline(), deadline + milliseconds(25) + milliseconds(10))
      << "the next deadline counts from when the late tick started: no catch-up burst";
}

TEST(RealtimePacer, TheFactorIsMeasuredOverWindowsOfAtLeastOneSecondAndSlowOnesCounted) {
  RealtimePacer pacer(0.01, 1.0, true);
  const Clock::time_point t0{};
  pacer.start(t0, 0.0);
  pacer.update_factor(t0 + milliseconds(900), 0.9);
  EXPECT_EQ(pacer.window_factor(), 0.0) << "no window closed before 1 s";
  EXPECT_TRUE(std::isnan(pacer.min_window_factor()));
  pacer.update_factor(t0 + milliseconds(1000), 1.0);
  EXPECT_NEAR(pacer.window_factor(), 1.0, 1e-12);
  EXPECT_EQ(pacer.slow_windows(), 0u);
  pacer.update_factor(t0 + milliseconds(3000), 1.5);  // 0.5 s simulated in 2 s
  EXPECT_NEAR(pacer.window_factor(), 0.25, 1e-12);
  EXPECT_NEAR(pacer.min_window_factor(), 0.25, 1e-12);
  EXPECT_EQ(pacer.slow_windows(), 1u);
  RealtimePacer lockstep(0.01, 1.0, false);
  lockstep.start(t0, 0.0);
  lockstep.update_factor(t0 + milliseconds(2000), 0.2);
  EXPECT_NEAR(lockstep.window_factor(), 0.1, 1e-12);
  EXPECT_EQ(lockstep.slow_windows(), 0u) << "only a realtime run is slow";
}

// ---- the run statistics

TEST(SimRunStats, OneValueOneNameAndNonFiniteNumbersAreNull) {
  SimRunStats s;
  s.scenario = "x";
  s.clock = "lockstep";
  s.sim_time_s = 20.0;
  s.wall_time_s = 0.5;
  for (int i = 1; i <= 101; ++i) s.add_latency_ms(i);
  s.commands_received[3] = 7;
  s.commands_refused[3] = 1;
  const auto j = nlohmann::json::parse(stats_json(s));
  EXPECT_DOUBLE_EQ(j["real_time_factor"].get<double>(), 40.0);
  EXPECT_FALSE(j.contains("speed_factor")) << "the real-time factor has one name";
  EXPECT_TRUE(j["real_time_factor_min_1s"].is_null()) << "no window: NaN written as null";
  EXPECT_EQ(j["latency_ms"]["count"].get<int>(), 101);
  EXPECT_DOUBLE_EQ(j["latency_ms"]["p50"].get<double>(), 51.0);
  EXPECT_DOUBLE_EQ(j["latency_ms"]["p99"].get<double>(), 100.0);
  EXPECT_DOUBLE_EQ(j["latency_ms"]["max"].get<double>(), 101.0);
  EXPECT_EQ(j["commands_received"]["3"].get<int>(), 7);
  EXPECT_EQ(j["commands_refused"]["3"].get<int>(), 1);
  EXPECT_FALSE(j.contains("simulated_faults"));
  EXPECT_TRUE(nlohmann::json::parse(stats_json(SimRunStats{}))["latency_ms"]["p50"].is_null());
  EXPECT_DOUBLE_EQ(nlohmann::json::parse(stats_json(SimRunStats{}))["real_time_factor"].get<double>(), 0.0);
}

}  // namespace
}  // namespace swarm
