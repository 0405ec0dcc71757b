// Per-agent views (core/agent_views.hpp): what each agent acts on. Own state
// of the tick, the neighbours its law needs (ControlLaw::needed_vehicles)
// chosen on the tick's truth, network faults per link j -> i on the
// neighbours only. Checked against measured outcomes: flights that collide
// without the right neighbour in the view, the ticks entries come from under
// a known delay, fate statistics, view sizes as the swarm grows.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "core/agent_views.hpp"
#include "core/formation_shapes.hpp"
#include "core/inprocess_run.hpp"
#include "core/neighbour_faults.hpp"
#include "core/scenario.hpp"

namespace swarm {
namespace {

constexpr double kPeriod = 0.01;  // 100 Hz states
constexpr double kInputTimeout = 0.5;

VehicleSnapshot at(VehicleId id, double x, double y, double vx = 0.0, double vy = 0.0) {
  VehicleSnapshot v;
  v.id = id;
  v.mode = VehicleMode::kActive;
  v.state.position = {x, y, 1.0};
  v.state.velocity = {vx, vy, 0.0};
  return v;
}

std::vector<VehicleId> neighbour_ids(const VehicleView& view) {
  std::vector<VehicleId> ids;
  for (const auto& n : view.neighbours) ids.push_back(n.vehicle.id);
  return ids;
}

const NeighbourEntry* entry(const VehicleView& view, VehicleId id) {
  for (const auto& n : view.neighbours)
    if (n.vehicle.id == id) return &n;
  return nullptr;
}

Formation chain(std::vector<std::pair<VehicleId, VehicleId>> pairs, std::vector<VehicleId> members, double distance) {
  Formation f;
  f.members = std::move(members);
  f.leader = f.members.front();
  for (auto [a, b] : pairs) f.edges.push_back({a, b, distance});
  return f;
}

// The paper's law, but told that only the formation neighbours matter: what
// a view built on the formation graph alone would hold.
class FormationNeighboursOnly final : public ControlLaw {
 public:
  explicit FormationNeighboursOnly(const ControllerConfig& config) : law_(config) {}
  AgentCycleResult compute(const AgentView& view) const override { return law_.compute(view); }
  void needed_vehicles(VehicleId self, const SwarmNeighbourhood& swarm, const LocalFormation& formation,
                       std::vector<std::size_t>& indices_out) const override {
    indices_out.clear();
    for (const auto& c : formation.constrained)
      if (c.id != self) swarm.indices_of(c.id, indices_out);
    std::sort(indices_out.begin(), indices_out.end());
  }

 private:
  PaperLaw law_;
};

// The leader flies to a goal 30 m ahead through a vehicle outside the
// formation: the two are never formation neighbours.
const char* kLeaderThroughAnOutsider = R"(
name: leader_through_outsider
world: {limits: {x: [-20, 60], y: [-20, 20], z: [0, 10]}}
vehicles:
  - {id: 1, position: [0, 0, 1]}
  - {id: 2, position: [15, 0.05, 1]}
formation: {leader: 1, members: [1], edges: []}
goal: {x: 30, y: 0}
run: {duration_s: 40}
)";

TEST(AgentViews, NonNeighboursClosingAtSpeedSeeEachOtherInTimeAndDoNotCollide) {
  const Scenario sc = parse_scenario(kLeaderThroughAnOutsider);
  InProcessOptions opt;
  opt.record_every_ticks = 1;
  const RunResult r = run_in_process(sc, opt);
  for (const auto& e : r.events) EXPECT_NE(e.kind, WorldEventKind::kCollisionVehicles) << "t=" << e.time;
  EXPECT_GT(r.min_separation, 0.5);
  EXPECT_LT(r.final_metrics.goal_error, 0.1) << "the leader got past the outsider to its goal";

  // When did 2 enter 1's view, and how fast and far were they then?
  const PaperLaw law(sc.controller);
  ViewBuilder views(law, sc.controller, {}, kPeriod, kInputTimeout);
  const LocalFormation local = local_formation(sc.formation, 1);
  VehicleView view;
  double fastest = 0.0, distance_when_seen = -1.0;
  for (std::size_t k = 0; k < r.samples.size(); ++k) {
    const auto& vs = r.samples[k].vehicles;
    fastest = std::max(fastest, vs[0].state.velocity.head<2>().norm());
    views.add_tick(k, vs);
    views.view_for(1, local, view);
    if (entry(view, 2) && distance_when_seen < 0.0)
      distance_when_seen = (vs[0].state.position - vs[1].state.position).head<2>().norm();
  }
  EXPECT_GT(fastest, 1.0) << "the leader must really fly at the outsider for the test to mean anything";
  EXPECT_GT(distance_when_seen, sc.controller.safety.range) << "seen from beyond the safety range: its closing speed counts";

  // The control: with only formation neighbours in the view, the same flight collides.
  const FormationNeighboursOnly blind(sc.controller);
  opt.law = &blind;
  opt.record_every_ticks = 0;
  const RunResult b = run_in_process(sc, opt);
  EXPECT_LT(b.min_separation, sc.world.collision_distance) << "a view without the outsider must fly through it";
}

TEST(AgentViews, FastClosingPairBeyondTheRangeIsInTheViewAtRestItIsNot) {
  ControllerConfig config;
  const PaperLaw law(config);
  const LocalFormation lone = local_formation(chain({}, {1}, 2.0), 1);
  const double gap = config.safety.range + 6.0;  // 12 m: beyond range, within the barrier's reach at 6 m/s
  ASSERT_GT(safety_search_radius(config.safety, 6.0), gap);
  ASSERT_LT(safety_search_radius(config.safety, 0.0), gap);
  VehicleView view;
  ViewBuilder closing(law, config, {}, kPeriod, kInputTimeout);
  closing.add_tick(0, {at(1, 0, 0, 3, 0), at(2, gap, 0.2, -3, 0)});
  closing.view_for(1, lone, view);
  EXPECT_EQ(neighbour_ids(view), (std::vector<VehicleId>{2}));
  closing.view_for(2, local_formation(chain({}, {1}, 2.0), 2), view);
  EXPECT_EQ(neighbour_ids(view), (std::vector<VehicleId>{1}));
  ViewBuilder resting(law, config, {}, kPeriod, kInputTimeout);
  resting.add_tick(0, {at(1, 0, 0), at(2, gap, 0.2)});
  resting.view_for(1, lone, view);
  EXPECT_TRUE(view.neighbours.empty());
}

TEST(AgentViews, AFormationChangeTakesEffectOnTheNextTick) {
  ControllerConfig config;
  const PaperLaw law(config);
  ViewBuilder views(law, config, {}, kPeriod, kInputTimeout);
  // Three vehicles 30 m apart, at rest: only the formation puts one in another's view.
  const std::vector<VehicleSnapshot> states{at(1, 0, 0), at(2, 30, 0), at(3, 0, 30)};
  const LocalFormation before = local_formation(chain({{1, 2}}, {1, 2, 3}, 30.0), 1);
  const LocalFormation after = local_formation(chain({{1, 3}}, {1, 2, 3}, 30.0), 1);
  VehicleView view;
  views.add_tick(0, states);
  views.view_for(1, before, view);
  EXPECT_EQ(neighbour_ids(view), (std::vector<VehicleId>{2}));
  views.add_tick(1, states);
  views.view_for(1, after, view);
  EXPECT_EQ(neighbour_ids(view), (std::vector<VehicleId>{3}));
  EXPECT_EQ(view.neighbours[0].state_tick, 1u);
}

TEST(AgentViews, AFaultOnLink2To1DelaysOnly2InVehicle1sView) {
  ControllerConfig config;
  const PaperLaw law(config);
  // 50 ms on 2 -> 1 only: five ticks.
  ViewBuilder views(law, config, LinkFaultSpec::parse("delay=50,vehicles=1,from=2"), kPeriod, kInputTimeout);
  const Formation triangle = chain({{1, 2}, {1, 3}, {2, 3}}, {1, 2, 3}, 2.0);
  std::map<VehicleId, LocalFormation> local;
  for (VehicleId id : {1u, 2u, 3u}) local[id] = local_formation(triangle, id);
  VehicleView view;
  for (std::uint64_t k = 0; k < 20; ++k) {
    // x = 0.01 k: a state's position says which tick it is from.
    const double x = 0.01 * static_cast<double>(k);
    views.add_tick(k, {at(1, x, 0), at(2, x + 2, 0), at(3, x + 1, 1.7)});
    views.view_for(1, local[1], view);
    ASSERT_TRUE(view.has_own);
    EXPECT_EQ(view.own.state.position.x(), x) << "own state: this tick's, at k=" << k;
    ASSERT_NE(entry(view, 3), nullptr);
    EXPECT_EQ(entry(view, 3)->state_tick, k);
    EXPECT_EQ(entry(view, 3)->vehicle.state.position.x(), x + 1);
    if (k < 5) {
      EXPECT_EQ(entry(view, 2), nullptr) << "nothing from 2 has arrived yet at k=" << k;
      EXPECT_EQ(view.neighbours_stale, 1u);
    } else {
      ASSERT_NE(entry(view, 2), nullptr);
      EXPECT_EQ(entry(view, 2)->state_tick, k - 5);
      EXPECT_EQ(entry(view, 2)->vehicle.state.position.x(), 0.01 * static_cast<double>(k - 5) + 2);
      EXPECT_EQ(view.neighbours_stale, 0u);
    }
    // The other direction and the other links are untouched.
    views.view_for(2, local[2], view);
    EXPECT_EQ(entry(view, 1)->state_tick, k);
    EXPECT_EQ(entry(view, 3)->state_tick, k);
    views.view_for(3, local[3], view);
    EXPECT_EQ(entry(view, 1)->state_tick, k);
    EXPECT_EQ(entry(view, 2)->state_tick, k);
  }
  EXPECT_LE(views.ticks_held(), 52u) << "only the input timeout's ticks are kept";
}

TEST(AgentViews, ANeighbourSilentForLongerThanTheInputTimeoutIsLeftOutOwnStateNever) {
  ControllerConfig config;
  const PaperLaw law(config);
  ViewBuilder views(law, config, LinkFaultSpec::parse("drop=1,vehicles=1"), kPeriod, kInputTimeout);
  const LocalFormation local = local_formation(chain({{1, 2}}, {1, 2}, 2.0), 1);
  VehicleView view;
  for (std::uint64_t k = 0; k < 100; ++k) {
    views.add_tick(k, {at(1, 0, 0), at(2, 2, 0)});
    views.view_for(1, local, view);
    EXPECT_TRUE(view.has_own);
    EXPECT_TRUE(view.neighbours.empty());
    EXPECT_EQ(view.neighbours_stale, 1u);
  }
  EXPECT_EQ(views.neighbours_stale(), 100u);
}

TEST(PerLinkFaults, FatesDoNotDependOnWhichTicksOrLinksAreAsked) {
  const LinkFaultSpec spec = LinkFaultSpec::parse("delay=20,jitter=30,drop=0.2,burst=150@0.1,seed=5");
  const std::uint64_t memory = 51;
  PerLinkFaults every(spec, LinkDirection::kState, kPeriod, memory);
  PerLinkFaults sparse(spec, LinkDirection::kState, kPeriod, memory);
  std::uint64_t compared = 0;
  for (std::uint64_t k = 0; k < 20000; ++k) {
    // `every` asks every link about every tick, `sparse` one link now and then,
    // and about a tick a little in the past: both must agree.
    std::map<std::pair<VehicleId, VehicleId>, PerLinkFaults::Fate> all;
    for (VehicleId i : {1u, 2u, 3u})
      for (VehicleId j : {1u, 2u, 3u})
        if (i != j) all[{i, j}] = every.fate(i, j, k);
    if (k % 97 < 30 && k >= 40) {
      const std::uint64_t back = k - (k % 13);
      const auto once = sparse.fate(1, 2, back);
      const auto again = every.fate(1, 2, back);
      EXPECT_EQ(once.lost, again.lost) << "tick " << back;
      EXPECT_EQ(once.arrival, again.arrival) << "tick " << back;
      const auto now = sparse.fate(1, 2, k);
      const auto& want = all[std::make_pair(VehicleId{1}, VehicleId{2})];
      EXPECT_EQ(now.lost, want.lost) << "tick " << k;
      EXPECT_EQ(now.arrival, want.arrival);
      compared += 2;
    }
  }
  EXPECT_GT(compared, 3000u);
  // Links are independent: 2 -> 1 is not 1 -> 2, and their losses are not the same samples.
  PerLinkFaults a(spec, LinkDirection::kState, kPeriod, memory);
  std::uint64_t both = 0, lost12 = 0, lost21 = 0;
  const std::uint64_t n = 200000;
  for (std::uint64_t k = 0; k < n; ++k) {
    const bool l12 = a.fate(2, 1, k).lost, l21 = a.fate(1, 2, k).lost;
    lost12 += l12;
    lost21 += l21;
    both += l12 && l21;
  }
  // Lost: drop or burst, 1 - 0.8 * 0.9 = 0.28 of the samples.
  EXPECT_NEAR(static_cast<double>(lost12) / n, 0.28, 0.02);
  EXPECT_NEAR(static_cast<double>(lost21) / n, 0.28, 0.02);
  EXPECT_NEAR(static_cast<double>(both) / n, 0.28 * 0.28, 0.01) << "independent links";
}

TEST(PerLinkFaults, DelayAndJitterGiveTheirArrivals) {
  PerLinkFaults f(LinkFaultSpec::parse("delay=30,jitter=20,seed=2"), LinkDirection::kState, kPeriod, 51);
  double lo = 1e9, hi = -1e9, sum = 0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    const auto fate = f.fate(1, 2, static_cast<std::uint64_t>(k));
    EXPECT_FALSE(fate.lost);
    const double delay_ms = (fate.arrival - k) * 10.0;
    lo = std::min(lo, delay_ms);
    hi = std::max(hi, delay_ms);
    sum += delay_ms;
  }
  EXPECT_GE(lo, 30.0 - 1e-6);
  EXPECT_LT(hi, 50.0 + 1e-6);
  EXPECT_NEAR(sum / n, 40.0, 0.3);
  EXPECT_EQ(PerLinkFaults::arrival_tick(5.0), 5u) << "on a boundary: acted on at that tick";
  EXPECT_EQ(PerLinkFaults::arrival_tick(4.999), 4u);
}

std::size_t largest_follower_view(std::size_t count, std::size_t* leader_view) {
  std::vector<VehicleId> ids;
  for (std::size_t i = 1; i <= count; ++i) ids.push_back(static_cast<VehicleId>(i));
  const Formation grid = make_shape("grid", ids, 1);
  const std::vector<Vec2> points = shape_points("grid", count, 2.0);
  std::vector<VehicleSnapshot> states;
  for (std::size_t i = 0; i < count; ++i) states.push_back(at(ids[i], points[i].x(), points[i].y()));
  ControllerConfig config;
  const PaperLaw law(config);
  ViewBuilder views(law, config, {}, kPeriod, kInputTimeout);
  views.add_tick(0, states);
  VehicleView view;
  std::size_t largest = 0;
  for (VehicleId id : ids) {
    views.view_for(id, local_formation(grid, id), view);
    if (id == grid.leader) *leader_view = view.neighbours.size();
    else largest = std::max(largest, view.neighbours.size());
  }
  return largest;
}

TEST(AgentViews, AViewStaysBoundedAsTheSwarmGrows) {
  std::size_t leader10 = 0, leader100 = 0, leader400 = 0;
  const std::size_t ten = largest_follower_view(10, &leader10);
  const std::size_t hundred = largest_follower_view(100, &leader100);
  const std::size_t four_hundred = largest_follower_view(400, &leader400);
  // A follower needs its lattice neighbours, the leader it is bound to and
  // whoever is within the safety range (6 m of a 2 m lattice): the swarm
  // grows 4x, a follower's view does not.
  EXPECT_LE(ten, 9u);
  EXPECT_LT(static_cast<double>(four_hundred), 1.15 * static_cast<double>(hundred)) << hundred << " -> " << four_hundred;
  EXPECT_LT(four_hundred, 40u);
  EXPECT_LT(four_hundred * sizeof(NeighbourEntry), 8192u);
  // The leader is bound to every member (every vehicle feels the goal, eq. 21): its view is the swarm.
  EXPECT_EQ(leader400, 399u);
  EXPECT_EQ(leader100, 99u);
}

NeighbourEntry sent(VehicleId id, std::uint64_t tick) { return {at(id, 0.01 * static_cast<double>(tick), 0), tick}; }

TEST(NeighbourFaults, ARealtimeAgentDelaysOnlyTheFaultedLinksEntries) {
  // 50 ms on 2 -> 1; views of tick k arrive at k T + 3 ms of wall time.
  NeighbourFaults faults(LinkFaultSpec::parse("delay=50,vehicles=1,from=2"), 1, kPeriod, kInputTimeout);
  std::vector<NeighbourEntry> acted;
  for (std::uint64_t k = 0; k < 40; ++k) {
    const double now = 0.01 * static_cast<double>(k) + 0.003;
    faults.receive(now, k, {sent(2, k), sent(3, k)});
    const std::uint32_t stale = faults.act_on(now, acted);
    const auto of = [&](VehicleId id) -> const NeighbourEntry* {
      for (const auto& e : acted)
        if (e.vehicle.id == id) return &e;
      return nullptr;
    };
    ASSERT_NE(of(3), nullptr);
    EXPECT_EQ(of(3)->state_tick, k);
    if (k < 5) {
      EXPECT_EQ(of(2), nullptr) << k;
      EXPECT_EQ(stale, 1u);
    } else {
      ASSERT_NE(of(2), nullptr) << k;
      EXPECT_EQ(of(2)->state_tick, k - 5) << "received 50 ms ago";
      EXPECT_EQ(stale, 0u);
    }
    // Halfway to the next view: nothing new from 2 has become usable (its next is due at the next view).
    faults.act_on(now + 0.005, acted);
    if (k >= 5) {
      EXPECT_EQ(of(2)->state_tick, k - 5);
    }
  }
}

TEST(NeighbourFaults, LosesTheSamplesALockstepRunLosesAndTimesOut) {
  const LinkFaultSpec spec = LinkFaultSpec::parse("drop=0.3,seed=4");
  ControllerConfig config;
  const PaperLaw law(config);
  ViewBuilder lockstep(law, config, spec, kPeriod, kInputTimeout);
  NeighbourFaults realtime(spec, 1, kPeriod, kInputTimeout);
  const LocalFormation local = local_formation(chain({{1, 2}}, {1, 2}, 2.0), 1);
  VehicleView view;
  std::vector<NeighbourEntry> acted;
  std::size_t fresh = 0;
  const std::uint64_t n = 3000;
  for (std::uint64_t k = 0; k < n; ++k) {
    lockstep.add_tick(k, {at(1, 0, 0), at(2, 2, 0)});
    lockstep.view_for(1, local, view);
    realtime.receive(0.01 * static_cast<double>(k), k, {{at(2, 2, 0), k}});
    realtime.act_on(0.01 * static_cast<double>(k), acted);
    ASSERT_EQ(acted.size(), view.neighbours.size());
    if (!acted.empty()) {
      EXPECT_EQ(acted[0].state_tick, view.neighbours[0].state_tick) << "tick " << k;
      fresh += acted[0].state_tick == k;
    }
  }
  EXPECT_NEAR(static_cast<double>(fresh) / n, 0.7, 0.03);
  // 600 ms on the link: every entry is 60 ticks old when usable, beyond the
  // 0.5 s input timeout: never acted on, always counted.
  NeighbourFaults slow(LinkFaultSpec::parse("delay=600"), 1, kPeriod, kInputTimeout);
  std::uint32_t stale = 0;
  for (std::uint64_t k = 0; k < 200; ++k) {
    slow.receive(0.01 * static_cast<double>(k), k, {{at(2, 2, 0), k}});
    stale += slow.act_on(0.01 * static_cast<double>(k), acted);
    EXPECT_TRUE(acted.empty()) << "tick " << k;
  }
  EXPECT_EQ(stale, 200u);
}

}  // namespace
}  // namespace swarm
