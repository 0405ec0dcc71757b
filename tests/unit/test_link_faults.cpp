// The simulated-time fault model (core/link_faults.hpp): spec parsing, which
// tick is delivered, when a command takes effect, drop and burst statistics,
// seeded streams per link.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "core/inprocess_run.hpp"
#include "core/link_faults.hpp"
#include "core/scenario.hpp"

namespace swarm {
namespace {

constexpr double kPeriod = 0.01;  // 100 Hz states

LinkFaultSpec spec(const std::string& text) { return LinkFaultSpec::parse(text); }

QuadInput input(double thrust) {
  QuadInput q;
  q.thrust = thrust;
  return q;
}

TEST(LinkFaultSpec, ParsesEveryKey) {
  const auto s = spec("delay=50, jitter=10,drop=0.2,burst=200@0.05,seed=7,vehicles=3,1-2,5");
  EXPECT_EQ(s.delay_ms, 50);
  EXPECT_EQ(s.jitter_ms, 10);
  EXPECT_EQ(s.drop, 0.2);
  EXPECT_EQ(s.burst_ms, 200);
  EXPECT_EQ(s.burst_fraction, 0.05);
  EXPECT_EQ(s.seed, 7u);
  EXPECT_EQ(s.vehicles, (std::vector<VehicleId>{1, 2, 3, 5}));
  EXPECT_TRUE(s.enabled());
  EXPECT_TRUE(s.applies_to(2));
  EXPECT_FALSE(s.applies_to(4));
  EXPECT_EQ(LinkFaultSpec::parse(s.to_string()).to_string(), s.to_string());
  // vehicles= in the middle: ids run to the next key.
  const auto m = spec("vehicles=2,3,delay=20");
  EXPECT_EQ(m.vehicles, (std::vector<VehicleId>{2, 3}));
  EXPECT_EQ(m.delay_ms, 20);
}

TEST(LinkFaultSpec, EmptyAndZeroAreDisabled) {
  EXPECT_FALSE(spec("").enabled());
  EXPECT_FALSE(spec("delay=0,drop=0,seed=3").enabled());
  EXPECT_FALSE(spec("burst=200@0").enabled());
  EXPECT_TRUE(spec("jitter=1").enabled());
  EXPECT_TRUE(spec("burst=100@0.1").enabled());
  EXPECT_TRUE(spec("").applies_to(9));
}

TEST(LinkFaultSpec, RejectsBadItemsWithTheirName) {
  for (const std::string bad : {"delay=-1", "delay=abc", "drop=1.5", "drop=-0.1", "burst=200", "burst=200@1",
                                "burst=x@0.1", "seed=-3", "seed=1.5", "wobble=3", "delay=50,,drop=0.1", "3",
                                "vehicles=0", "vehicles=4-2", "vehicles=1,vehicles=2", "delay=6000,jitter=6000",
                                "delay=nan", "delay=inf", "delay=1,delay=2", "seed=1,drop=0,seed=2"}) {
    try {
      (void)spec(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("fault spec item"), std::string::npos) << e.what();
    }
  }
}

TEST(StateLink, FaultFreeDeliversEveryTickAtOnce) {
  StateLink link(spec(""), 1, kPeriod);
  for (std::uint64_t k = 0; k < 100; ++k) {
    const StateView v = link.publish(k);
    ASSERT_TRUE(v.has_state);
    EXPECT_EQ(v.tick, k);
    EXPECT_TRUE(v.fresh);
    EXPECT_EQ(v.phase, 0.0);
  }
}

TEST(StateLink, DelaySelectsTheTickItArrivedBy) {
  StateLink link(spec("delay=50"), 1, kPeriod);
  for (std::uint64_t k = 0; k < 5; ++k) EXPECT_FALSE(link.publish(k).has_state) << k;
  for (std::uint64_t k = 5; k < 100; ++k) {
    const StateView v = link.publish(k);
    ASSERT_TRUE(v.has_state);
    EXPECT_EQ(v.tick, k - 5);  // 50 ms = 5 periods: on the boundary counts as arrived
    EXPECT_TRUE(v.fresh);
  }
  // Less than a period costs nothing but arrives mid-tick.
  StateLink short_link(spec("delay=5"), 1, kPeriod);
  const StateView v = short_link.publish(0);
  EXPECT_EQ(v.tick, 0u);
  EXPECT_NEAR(v.phase, 0.5, 1e-12);
  StateLink odd_link(spec("delay=25"), 1, kPeriod);
  for (std::uint64_t k = 0; k < 2; ++k) EXPECT_FALSE(odd_link.publish(k).has_state);
  EXPECT_EQ(odd_link.publish(2).tick, 0u);
}

TEST(CommandLink, TakesEffectAtTheTickItsDelaySelects) {
  CommandLink now(spec(""), 1, kPeriod);
  now.send(0, 0.0, input(1));
  ASSERT_TRUE(now.due(0));
  EXPECT_EQ(now.due(0), std::nullopt);  // applied once

  CommandLink delayed(spec("delay=30"), 1, kPeriod);
  delayed.send(10, 0.0, input(1));
  for (std::uint64_t m = 10; m < 13; ++m) EXPECT_EQ(delayed.due(m), std::nullopt) << m;
  const auto applied = delayed.due(13);
  ASSERT_TRUE(applied);
  EXPECT_EQ(applied->thrust, 1.0);

  // A state arriving mid-tick: state 25 ms + command 25 ms = 5 ticks, as realtime.
  CommandLink half(spec("delay=25"), 1, kPeriod);
  half.send(2, 0.5, input(2));  // computed when state 0 arrived at 2.5 ticks
  for (std::uint64_t m = 2; m < 5; ++m) EXPECT_EQ(half.due(m), std::nullopt);
  EXPECT_TRUE(half.due(5));
}

TEST(CommandLink, NewestAnswerWinsAndOlderLateOnesAreDiscarded) {
  CommandLink link(spec("delay=10,jitter=200,seed=3"), 1, kPeriod);
  std::uint64_t last_applied = 0;
  int applied = 0;
  for (std::uint64_t k = 0; k < 2000; ++k) {
    link.send(k, 0.0, input(static_cast<double>(k)));
    if (auto c = link.due(k)) {
      const auto answered = static_cast<std::uint64_t>(c->thrust);
      if (applied > 0) { EXPECT_GT(answered, last_applied); }
      EXPECT_LE(answered + 1, k + 1);
      EXPECT_GE(k, answered + 1);  // at least the 10 ms fixed delay
      last_applied = answered;
      ++applied;
    }
  }
  EXPECT_GT(applied, 100);
}

TEST(StateLink, DropMeansNothingNewAndViewsNeverGoBack) {
  StateLink link(spec("delay=20,jitter=40,drop=0.3,seed=11"), 2, kPeriod);
  std::uint64_t fresh = 0, stale = 0;
  std::uint64_t last = 0;
  bool any = false;
  const std::uint64_t n = 100000;
  for (std::uint64_t k = 0; k < n; ++k) {
    const StateView v = link.publish(k);
    if (!v.has_state) continue;
    if (any) { EXPECT_GE(v.tick, last); }
    EXPECT_LE(v.tick + 2, k + 1);  // the 20 ms fixed part
    if (v.fresh) {
      ++fresh;
      if (any) { EXPECT_GT(v.tick, last); }
    } else {
      ++stale;
      EXPECT_EQ(v.tick, last);
    }
    last = v.tick;
    any = true;
  }
  EXPECT_NEAR(static_cast<double>(link.lost()) / n, 0.3, 0.01);
  EXPECT_GT(stale, 0.25 * n);  // drops, plus reordered ones overtaken by newer
  EXPECT_GT(fresh, 0.4 * n);
}

TEST(LinkFaultProcess, SameSeedSameFatesOtherSeedOrLinkDiffers) {
  auto fates = [](const LinkFaultSpec& s, LinkDirection d, VehicleId id) {
    LinkFaultProcess p(s, d, id);
    std::vector<double> out;
    for (int i = 0; i < 1000; ++i) {
      const auto f = p.send(i * kPeriod);
      out.push_back(f.lost ? -1.0 : f.delay_ms);
    }
    return out;
  };
  const auto a = spec("delay=10,jitter=30,drop=0.2,burst=100@0.1,seed=5");
  const auto b = spec("delay=10,jitter=30,drop=0.2,burst=100@0.1,seed=6");
  EXPECT_EQ(fates(a, LinkDirection::kState, 1), fates(a, LinkDirection::kState, 1));
  EXPECT_NE(fates(a, LinkDirection::kState, 1), fates(b, LinkDirection::kState, 1));
  EXPECT_NE(fates(a, LinkDirection::kState, 1), fates(a, LinkDirection::kState, 2));
  EXPECT_NE(fates(a, LinkDirection::kState, 1), fates(a, LinkDirection::kCommand, 1));
}

TEST(LinkFaultProcess, VehiclesSelectsTheLinks) {
  const auto s = spec("drop=1,vehicles=2");
  LinkFaultProcess two(s, LinkDirection::kCommand, 2), three(s, LinkDirection::kCommand, 3);
  for (int i = 0; i < 100; ++i) {
    EXPECT_TRUE(two.send(i * kPeriod).lost);
    EXPECT_FALSE(three.send(i * kPeriod).lost);
  }
}

TEST(LinkFaultProcess, BurstsHaveTheirMeanLengthAndFractionOfTime) {
  // Gilbert-Elliott: 200 ms mean bursts, 10 % of the time.
  LinkFaultProcess p(spec("burst=200@0.1,seed=9"), LinkDirection::kState, 1);
  const double dt = 0.001;
  const int n = 20'000'000;  // 20 000 s
  int bad = 0, bursts = 0;
  bool was_bad = false;
  for (int i = 0; i < n; ++i) {
    const bool b = p.in_burst(i * dt);
    bad += b;
    if (b && !was_bad) ++bursts;
    was_bad = b;
  }
  EXPECT_NEAR(static_cast<double>(bad) / n, 0.1, 0.01);
  const double mean_ms = 1e3 * bad * dt / bursts;
  EXPECT_NEAR(mean_ms, 200.0, 15.0);
  // Losses come in runs: at 100 Hz, the chance that the sample after a lost one
  // is lost too is about 1 - 10 ms / 200 ms, not the 10 % of independent loss.
  LinkFaultProcess q(spec("burst=200@0.1,seed=9"), LinkDirection::kState, 1);
  int lost = 0, lost_after_lost = 0;
  bool prev = false;
  for (int i = 0; i < 2'000'000; ++i) {
    const bool l = q.send(i * kPeriod).lost;
    if (prev) {
      ++lost;
      lost_after_lost += l;
    }
    prev = l;
  }
  EXPECT_GT(static_cast<double>(lost_after_lost) / lost, 0.9);
}

TEST(LinkFaultProcess, BurstProcessDoesNotDependOnHowOftenItIsAsked) {
  LinkFaultProcess fine(spec("burst=50@0.2,seed=4"), LinkDirection::kCommand, 7);
  LinkFaultProcess coarse(spec("burst=50@0.2,seed=4"), LinkDirection::kCommand, 7);
  for (int i = 0; i < 200000; ++i) {
    const bool f = fine.in_burst(i * 0.001);
    if (i % 10 == 0) { EXPECT_EQ(coarse.in_burst(i * 0.001), f) << i; }
  }
}

TEST(AgentInput, TimesOutInSimulatedTime) {
  StateView v{true, 100, false, 0.0};
  EXPECT_EQ(classify_agent_input(v, 150, kPeriod, 0.5), AgentInput::kStale);  // 0.5 s: still fresh enough
  EXPECT_EQ(classify_agent_input(v, 151, kPeriod, 0.5), AgentInput::kTimedOut);
  v.fresh = true;
  EXPECT_EQ(classify_agent_input(v, 151, kPeriod, 0.5), AgentInput::kFresh);
  EXPECT_EQ(classify_agent_input(StateView{}, 3, kPeriod, 0.5), AgentInput::kNone);
}

TEST(StateHistory, FindsForgetsAndIsBounded) {
  StateHistory<int> h(4);
  for (int k = 0; k < 6; ++k) h.add(static_cast<std::uint64_t>(k), k * 10);
  h.add(5, 999);  // a retransmission: ignored
  EXPECT_EQ(h.size(), 4u);
  EXPECT_EQ(h.find(1), nullptr);
  ASSERT_NE(h.find(5), nullptr);
  EXPECT_EQ(*h.find(5), 50);
  h.forget_before(4);
  EXPECT_EQ(h.size(), 2u);
  EXPECT_EQ(h.find(3), nullptr);
}

// The in-process runner through the model: what sim_world and the agents must
// reproduce in lockstep (tests/integration/test_simulated_faults.cpp).
RunResult fly(const Scenario& sc, std::optional<std::string> states, std::optional<std::string> commands, double duration) {
  InProcessOptions opt;
  opt.duration_s = duration;
  opt.record_every_ticks = 1;
  if (states) opt.state_faults = spec(*states);
  if (commands) opt.command_faults = spec(*commands);
  return run_in_process(sc, opt);
}

bool same_trajectory(const RunResult& a, const RunResult& b) {
  if (a.samples.size() != b.samples.size()) return false;
  for (std::size_t i = 0; i < a.samples.size(); ++i)
    for (std::size_t v = 0; v < a.samples[i].vehicles.size(); ++v)
      if (a.samples[i].vehicles[v].state.position != b.samples[i].vehicles[v].state.position ||
          a.samples[i].vehicles[v].state.velocity != b.samples[i].vehicles[v].state.velocity)
        return false;
  return true;
}

TEST(InProcessFaults, FaultFreeSpecIsBitIdenticalToNoModel) {
  const Scenario sc = load_scenario(std::string(SWARM_SOURCE_DIR) + "/deploy/scenarios/paper_delta.yaml");
  const auto plain = fly(sc, std::nullopt, std::nullopt, 20);
  const auto zero = fly(sc, "delay=0,drop=0,seed=9", "seed=4", 20);
  EXPECT_TRUE(same_trajectory(plain, zero));
  EXPECT_EQ(zero.link_faults.states_lost, 0u);
  EXPECT_EQ(zero.link_faults.commands_applied, zero.link_faults.commands_sent);
}

TEST(InProcessFaults, SeedsReproduceAndDiffer) {
  const Scenario sc = load_scenario(std::string(SWARM_SOURCE_DIR) + "/deploy/scenarios/paper_delta.yaml");
  const auto a = fly(sc, "delay=20,jitter=10,drop=0.2,seed=1", "delay=20,drop=0.2,seed=1", 20);
  const auto b = fly(sc, "delay=20,jitter=10,drop=0.2,seed=1", "delay=20,drop=0.2,seed=1", 20);
  const auto c = fly(sc, "delay=20,jitter=10,drop=0.2,seed=2", "delay=20,drop=0.2,seed=1", 20);
  EXPECT_TRUE(same_trajectory(a, b));
  EXPECT_FALSE(same_trajectory(a, c));
  // Per link j -> i: every vehicle needs its two formation neighbours, 6 links.
  EXPECT_NEAR(static_cast<double>(a.link_faults.states_lost) / (6.0 * 2001), 0.2, 0.03);
}

TEST(InProcessFaults, A200msNetworkDelayChangesTheLawButNotTheOwnLoop) {
  const Scenario sc = load_scenario(std::string(SWARM_SOURCE_DIR) + "/deploy/scenarios/paper_delta.yaml");
  const auto plain = fly(sc, std::nullopt, std::nullopt, 20);
  const auto delayed = fly(sc, "delay=200", std::nullopt, 20);
  EXPECT_FALSE(same_trajectory(plain, delayed));
  // Own state is onboard: every agent commands from tick 0. Its two
  // neighbours' states arrive from tick 20 on: left out for ticks 0-19.
  EXPECT_EQ(delayed.samples[0].commands.size(), 3u);
  EXPECT_EQ(delayed.link_faults.neighbours_stale, 3u * 2u * 20u);
  EXPECT_EQ(delayed.link_faults.answers_not_commanding, 0u);
}

TEST(InProcessFaults, ALostCommandLinkEndsInFailsafeOthersFlyOn) {
  const Scenario sc = load_scenario(std::string(SWARM_SOURCE_DIR) + "/deploy/scenarios/paper_delta.yaml");
  // Vehicle 2's commands all lost from the start: it never leaves the ground
  // state "waiting"; 1 and 3 fly. Then every command of 2 after t = 0 lost
  // by a long burst would end in failsafe; here: drop=1 for vehicle 2 only.
  const auto r = fly(sc, std::nullopt, "drop=1,vehicles=2", 10);
  EXPECT_EQ(r.final_vehicles[1].mode, VehicleMode::kWaiting);
  EXPECT_EQ(r.final_vehicles[0].mode, VehicleMode::kActive);
  EXPECT_EQ(r.final_vehicles[2].mode, VehicleMode::kActive);
  EXPECT_EQ(r.link_faults.commands_lost, 1001u);
}

TEST(InProcessFaults, ANetworkOutageLeavesNeighboursOutButAgentsKeepFlying) {
  const Scenario sc = load_scenario(std::string(SWARM_SOURCE_DIR) + "/deploy/scenarios/paper_delta.yaml");
  // 2 s outages of every link, 90 % of the time: neighbours' states older than
  // the input timeout (0.5 s) are left out, but each agent has its own state
  // onboard and keeps commanding: no failsafe (it was the outcome while own
  // state came over the same link).
  const auto r = fly(sc, "burst=2000@0.9,seed=3", std::nullopt, 60);
  EXPECT_GT(r.link_faults.neighbours_stale, 1000u);
  EXPECT_EQ(r.link_faults.answers_not_commanding, 0u);
  for (const auto& e : r.events) EXPECT_NE(e.kind, WorldEventKind::kFailsafeEnter) << "t=" << e.time;
  // A lost command link still stops its vehicle: the actuation path.
  const auto c = fly(sc, std::nullopt, "burst=2000@0.9,seed=3", 60);
  bool failsafe = false;
  for (const auto& e : c.events) failsafe |= e.kind == WorldEventKind::kFailsafeEnter;
  EXPECT_TRUE(failsafe);
}

}  // namespace
}  // namespace swarm
