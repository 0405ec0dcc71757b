// The mission keeper (core/mission_keeper.hpp), revision merging
// (core/mission.hpp) and the faulted-view rule (core/link_faults.hpp): what
// each does at a tick, checked against the scenario text and the rules the
// headers state.
#include <gtest/gtest.h>

#include "core/link_faults.hpp"
#include "core/mission_keeper.hpp"
#include "core/scenario.hpp"

namespace swarm {
namespace {

// Three vehicles; the timeline moves the goal at 1 s, then tries to add an
// obstacle on top of vehicle 1 at 2 s (refused: it covers a vehicle) and
// adds one elsewhere at 2 s.
const std::string kScenario = R"(
world: {limits: {x: [-20, 20], y: [-20, 20]}}
vehicles:
  - {id: 1, position: [0, 0]}
  - {id: 2, position: [2, 0]}
  - {id: 3, position: [1, 1.7]}
formation:
  distances: [[0, 2, 2], [2, 0, 2], [2, 2, 0]]
goal: {x: 3, y: 2}
obstacles:
  - {id: 1, x: -5, y: -5, radius: 0.5}
timeline:
  - {at: 1.0, goal: {x: 8, y: -1}}
  - {at: 2.0, obstacle_add: {id: 2, x: 0, y: 0, radius: 0.5}}
  - {at: 2.0, obstacle_add: {id: 3, x: 9, y: 9, radius: 0.5}}
)";

WorldState at_time(const Scenario& sc, const MissionKeeper& keeper, double t) {
  WorldState world = initial_world(sc, keeper.mission());
  world.time = t;
  return world;
}

TEST(MissionKeeper, StartsFromTheScenarioAndGivesTheWorldItsObstacles) {
  const Scenario sc = parse_scenario(kScenario);
  const MissionKeeper keeper(sc);
  EXPECT_EQ(keeper.mission().revisions, (MissionRevisions{1, 1, 1}));
  ASSERT_TRUE(keeper.mission().goal);
  EXPECT_EQ(*keeper.mission().goal, Vec2(3, 2));
  const WorldState world = initial_world(sc, keeper.mission());
  ASSERT_EQ(world.vehicles.size(), 3u);
  EXPECT_EQ(world.vehicles[2].state.position, Eigen::Vector3d(1, 1.7, 0));
  ASSERT_EQ(world.obstacles.size(), 1u);
  EXPECT_EQ(world.obstacles[0].id, 1u);
  EXPECT_EQ(world.tick, 0u);
}

TEST(MissionKeeper, AppliesATimelineEventAtItsTimeAndNotBefore) {
  const Scenario sc = parse_scenario(kScenario);
  MissionKeeper keeper(sc);
  WorldState world = at_time(sc, keeper, 0.99);
  KeeperUpdate u = keeper.update(world);
  EXPECT_FALSE(u.changed);
  EXPECT_TRUE(u.notes.empty());
  world.time = 1.0;
  u = keeper.update(world);
  EXPECT_TRUE(u.changed);
  ASSERT_EQ(u.notes.size(), 1u);
  EXPECT_FALSE(u.notes[0].refused);
  EXPECT_DOUBLE_EQ(u.notes[0].time, 1.0);
  EXPECT_EQ(u.notes[0].text.rfind("timeline: ", 0), 0u) << u.notes[0].text;
  EXPECT_EQ(*keeper.mission().goal, Vec2(8, -1));
  EXPECT_EQ(keeper.mission().revisions, (MissionRevisions{1, 2, 1}));
  world.time = 1.5;
  EXPECT_FALSE(keeper.update(world).changed) << "an event is applied once";
}

TEST(MissionKeeper, AnEventOnTopOfAVehicleIsRefusedAndReportedTheNextOneStillApplies) {
  const Scenario sc = parse_scenario(kScenario);
  MissionKeeper keeper(sc);
  WorldState world = at_time(sc, keeper, 2.0);
  const KeeperUpdate u = keeper.update(world);  // all three due at once
  ASSERT_EQ(u.notes.size(), 3u);
  EXPECT_FALSE(u.notes[0].refused);
  EXPECT_TRUE(u.notes[1].refused);
  EXPECT_NE(u.notes[1].text.find("timeline event rejected"), std::string::npos) << u.notes[1].text;
  EXPECT_NE(u.notes[1].text.find("covers vehicle 1"), std::string::npos) << u.notes[1].text;
  EXPECT_FALSE(u.notes[2].refused);
  // One obstacle change applied (revision 2), the refused one left no trace.
  EXPECT_EQ(keeper.mission().revisions.obstacles, 2u);
  ASSERT_EQ(world.obstacles.size(), 2u);
  EXPECT_EQ(world.obstacles[1].id, 3u);
}

TEST(MissionKeeper, AdoptsOnlyTheItemsOfAReceivedMissionWithNewerRevisions) {
  const Scenario sc = parse_scenario(kScenario);
  MissionKeeper keeper(sc);
  WorldState world = at_time(sc, keeper, 0.0);
  Mission received = keeper.mission();
  received.goal = Vec2(-4, 4);  // same revision: not news
  received.obstacles.push_back({7, Vec2(10, 10), 1.0});
  received.revisions.obstacles = 5;
  EXPECT_TRUE(keeper.is_news(received.revisions));
  const KeeperUpdate u = keeper.update(world, &received);
  EXPECT_TRUE(u.changed);
  EXPECT_TRUE(u.adopted.obstacles);
  EXPECT_FALSE(u.adopted.goal);
  EXPECT_FALSE(u.adopted.formation);
  EXPECT_EQ(*keeper.mission().goal, Vec2(3, 2));
  EXPECT_EQ(keeper.mission().revisions, (MissionRevisions{1, 1, 5}));
  EXPECT_EQ(world.obstacles.size(), 2u) << "the world flies the adopted obstacles";
  // An older revision arriving late changes nothing.
  received.revisions.obstacles = 4;
  received.obstacles.clear();
  EXPECT_FALSE(keeper.is_news(received.revisions));
  EXPECT_FALSE(keeper.update(world, &received).changed);
  EXPECT_EQ(keeper.mission().obstacles.size(), 2u);
}

TEST(MissionRevisionMerging, NewerItemsAndSupersedingRevisions) {
  const MissionItems n = newer_items({3, 1, 2}, {3, 2, 1});
  EXPECT_FALSE(n.formation);
  EXPECT_TRUE(n.goal);
  EXPECT_FALSE(n.obstacles) << "an older revision is not newer";
  EXPECT_FALSE(newer_items({1, 1, 1}, {1, 1, 1}).any());
  // A mission published over a running one wins every item; over nothing it is revision 1.
  const MissionRevisions running{4, 0, 9};
  const MissionRevisions next = superseding(running);
  EXPECT_TRUE(newer_items(running, next).formation && newer_items(running, next).goal &&
              newer_items(running, next).obstacles);
  EXPECT_EQ(next, (MissionRevisions{5, 1, 10}));
  EXPECT_EQ(superseding({0, 0, 0}), (MissionRevisions{1, 1, 1}));
}

// The agent's rule on a faulted link (sim_world's views; the in-process runner).
TEST(FaultedView, ActsOnTheHeldTickWithinTheInputTimeoutElseNotCommanding) {
  StateHistory<int> history;
  for (std::uint64_t k = 0; k <= 60; ++k) history.add(k, static_cast<int>(100 + k));
  const double period = 0.01, timeout = 0.5;
  EXPECT_EQ(faulted_view_states(StateView{false, 0, false, 0.0}, 60, period, timeout, history), nullptr)
      << "nothing received yet";
  const int* fresh = faulted_view_states(StateView{true, 58, true, 0.3}, 60, period, timeout, history);
  ASSERT_NE(fresh, nullptr);
  EXPECT_EQ(*fresh, 158);
  // Nothing new: the held state again while it is at most 0.5 s (50 ticks) old.
  const int* stale = faulted_view_states(StateView{true, 10, false, 0.0}, 60, period, timeout, history);
  ASSERT_NE(stale, nullptr);
  EXPECT_EQ(*stale, 110);
  EXPECT_EQ(faulted_view_states(StateView{true, 9, false, 0.0}, 60, period, timeout, history), nullptr)
      << "51 ticks old: timed out";
  history.forget_before(20);
  EXPECT_EQ(faulted_view_states(StateView{true, 15, true, 0.0}, 60, period, timeout, history), nullptr)
      << "a tick no longer kept";
}

}  // namespace
}  // namespace swarm
