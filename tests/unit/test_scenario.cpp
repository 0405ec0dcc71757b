// Scenario loading: a valid file gives the values it states (defaults from
// Table I otherwise); every malformed input throws ScenarioError with a
// one-line message that starts with the source and names the field.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "core/mission.hpp"
#include "core/scenario.hpp"

namespace swarm {
namespace {

const std::string kMinimal = R"(
vehicles:
  - {id: 2, position: [2, 0, 0.5]}
  - {id: 1, position: [0, 0]}
formation:
  distances: [[0, 2], [2, 0]]
)";

TEST(ParseScenario, MinimalValid) {
  const Scenario s = parse_scenario(kMinimal);
  EXPECT_EQ(s.source, "<string>");
  ASSERT_EQ(s.vehicles.size(), 2u);
  EXPECT_EQ(s.vehicles[0].id, 1u) << "vehicles are sorted by id";
  EXPECT_EQ(s.vehicles[1].id, 2u);
  EXPECT_EQ(s.vehicles[0].initial.position, Eigen::Vector3d(0, 0, 0)) << "z defaults to the ground";
  EXPECT_EQ(s.vehicles[1].initial.position, Eigen::Vector3d(2, 0, 0.5));
  EXPECT_EQ(s.vehicles[1].initial.velocity, Eigen::Vector3d::Zero());
  // Formation: members are the vehicles in ascending id order; the first leads unless told.
  EXPECT_EQ(s.formation.members, (std::vector<VehicleId>{1, 2}));
  EXPECT_EQ(s.formation.leader, 1u);
  ASSERT_EQ(s.formation.edges.size(), 1u);
  EXPECT_DOUBLE_EQ(s.formation.edges[0].distance, 2.0);
  EXPECT_FALSE(s.goal);
  EXPECT_TRUE(s.obstacles.empty());
  EXPECT_TRUE(s.timeline.empty());
  // Defaults are Table I of the paper.
  EXPECT_DOUBLE_EQ(s.formation.gains.k, 1.4);
  EXPECT_DOUBLE_EQ(s.formation.gains.b, 3.0);
  EXPECT_EQ(s.controller.position.gains, (std::array<double, 4>{3.0, 0.9, 0.75, 0.7}));
  EXPECT_EQ(s.controller.position.bounds, (std::array<double, 4>{0.8, 0.6, 0.3, 0.15}));
  // Teel's order by default (docs/corrections.md section 5); the paper's
  // scenarios name eq. (49)'s.
  EXPECT_EQ(s.controller.position.bounds_order, BoundsOrder::kB1Outermost);
  EXPECT_DOUBLE_EQ(s.world.vehicle.mass, 1.0);
  EXPECT_DOUBLE_EQ(s.world.vehicle.gravity, 9.81);
}

TEST(ParseScenario, MatrixRowsFollowAscendingVehicleIds) {
  // Vehicles listed 3, 1, 2: row/column r of the matrix is the r-th smallest id.
  const Scenario s = parse_scenario(R"(
vehicles:
  - {id: 3, position: [0, 3]}
  - {id: 1, position: [0, 0]}
  - {id: 2, position: [2, 0]}
formation:
  distances: [[0, 2, 3], [2, 0, 4], [3, 4, 0]]
)");
  EXPECT_EQ(desired_distance(s.formation, 1, 2), std::optional<double>(2.0));
  EXPECT_EQ(desired_distance(s.formation, 1, 3), std::optional<double>(3.0));
  EXPECT_EQ(desired_distance(s.formation, 3, 2), std::optional<double>(4.0));
}

TEST(ParseScenario, ValuesAreRead) {
  const Scenario s = parse_scenario(R"(
name: test
world: {physics_rate_hz: 500, state_rate_hz: 50, command_timeout_s: 0.25, collision_distance_m: 0.4,
        limits: {x: [-10, 10], y: [-8, 8]}}
vehicle: {mass_kg: 1.5, gravity_mps2: 9.8}
vehicles:
  - {id: 1, position: [0, 0, 1], yaw: 0.3}
  - {id: 4, position: [2, 0, 1]}
  - {id: 9, position: [1, 1.7, 1]}
formation:
  leader: 4
  distances: [[0, 2, 2], [2, 0, 2], [2, 2, 0]]
  gains: {k: 1.0, b: 2.0}
goal: [3, 2]
obstacles:
  - {id: 5, x: -4, y: 1, radius: 0.5}
controller:
  altitude_setpoint_m: 2.0
  nested_saturation: {gains: [4, 3, 2, 1], bounds: [1, 2, 3, 4], bounds_order: b1_outermost}
  obstacle: {k_rep: 0.7, influence_distance_m: 1.5, max_force_m: 3}
)");
  EXPECT_EQ(s.name, "test");
  EXPECT_DOUBLE_EQ(s.world.physics_rate_hz, 500);
  EXPECT_DOUBLE_EQ(s.world.state_rate_hz, 50);
  EXPECT_EQ(s.world.physics_steps_per_tick(), 10);
  EXPECT_DOUBLE_EQ(s.world.command_timeout_s, 0.25);
  EXPECT_DOUBLE_EQ(s.world.collision_distance, 0.4);
  EXPECT_DOUBLE_EQ(s.world.limits.y_min, -8);
  EXPECT_DOUBLE_EQ(s.world.vehicle.mass, 1.5);
  EXPECT_DOUBLE_EQ(s.controller.vehicle.mass, 1.5) << "the controller assumes the simulated mass";
  EXPECT_DOUBLE_EQ(s.vehicles[0].initial.euler.z(), 0.3);
  EXPECT_EQ(s.formation.leader, 4u);
  EXPECT_EQ(s.formation.edges.size(), 3u);
  ASSERT_TRUE(s.goal);
  EXPECT_EQ(*s.goal, Vec2(3, 2));
  ASSERT_EQ(s.obstacles.size(), 1u);
  EXPECT_EQ(s.obstacles[0].id, 5u);
  EXPECT_DOUBLE_EQ(s.obstacles[0].radius, 0.5);
  EXPECT_DOUBLE_EQ(s.controller.altitude_setpoint, 2.0);
  EXPECT_EQ(s.controller.position.gains, (std::array<double, 4>{4, 3, 2, 1}));
  EXPECT_EQ(s.controller.position.bounds_order, BoundsOrder::kB1Outermost);
  EXPECT_DOUBLE_EQ(s.controller.obstacle.influence_distance, 1.5);
  EXPECT_DOUBLE_EQ(s.world.failsafe.altitude_setpoint, 2.0);
}

// --- malformed inputs -------------------------------------------------------

const std::string kTwo = R"(vehicles:
  - {id: 1, position: [0, 0, 0]}
  - {id: 2, position: [2, 0, 0]}
)";
const std::string kThree = R"(vehicles:
  - {id: 1, position: [0, 0, 0]}
  - {id: 2, position: [2, 0, 0]}
  - {id: 3, position: [0, 2, 0]}
)";
const std::string kFour = R"(vehicles:
  - {id: 1, position: [0, 0, 0]}
  - {id: 2, position: [3, 0, 0]}
  - {id: 3, position: [0, 3, 0]}
  - {id: 4, position: [3, 3, 0]}
)";
const std::string kPairFormation = "formation:\n  distances: [[0, 2], [2, 0]]\n";

// The message of the ScenarioError thrown by parse_scenario(text), or a failure.
std::string error_of(const std::string& text) {
  try {
    parse_scenario(text, "<test>");
  } catch (const ScenarioError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "threw something other than ScenarioError: " << e.what();
    return {};
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return {};
}

struct BadCase {
  const char* label;
  std::string yaml;
  const char* field;  // must appear in the message
};

TEST(ParseScenario, BadInputsNameTheField) {
  const std::vector<BadCase> cases = {
      {"duplicate id", "vehicles:\n  - {id: 3, position: [0, 0]}\n  - {id: 3, position: [1, 0]}\n" + kPairFormation,
       "vehicles[1].id"},
      {"rows", kTwo + "formation:\n  distances: [[0, 2]]\n", "formation.distances"},
      {"gain 0", kTwo + kPairFormation + "controller:\n  nested_saturation: {gains: [0, 1, 1, 1]}\n",
       "controller.nested_saturation.gains[0]"},
      {"negative gain", kTwo + kPairFormation + "controller:\n  nested_saturation: {gains: [1, 1, -2, 1]}\n",
       "controller.nested_saturation.gains[2]"},
      {"goal in obstacle", kTwo + kPairFormation + "obstacles: [{id: 1, x: 4, y: 4, radius: 1}]\ngoal: {x: 4, y: 4.5}\n",
       "goal"},
      {"unknown key", kTwo + kPairFormation + "controller:\n  altitude_setpoint: 1.0\n", "controller.altitude_setpoint"},
      {"unknown top key", kTwo + kPairFormation + "obstacle: []\n", "obstacle"},
      {"not symmetric", kThree + "formation:\n  distances: [[0, 2, 2], [2, 0, 2], [2, 2.5, 0]]\n",
       "formation.distances"},
      {"triangle", kThree + "formation:\n  distances: [[0, 1, 3], [1, 0, 1], [3, 1, 0]]\n", "triangle inequality"},
      // Every triangle holds, but four points all 2 m apart need 3 dimensions.
      {"not planar",
       kFour + "formation:\n  distances: [[0, 2, 2, 2], [2, 0, 2, 2], [2, 2, 0, 2], [2, 2, 2, 0]]\n",
       "need 3 dimensions"},
      {"zero off-diagonal", kTwo + "formation:\n  distances: [[0, 0], [0, 0]]\n", "formation.distances[0][1]"},
      {"NaN distance", kTwo + "formation:\n  distances: [[0, .nan], [.nan, 0]]\n", "formation.distances[0][1]"},
      {"NaN scalar", kTwo + kPairFormation + "goal: {x: .nan, y: 0}\n", "goal.x"},
      {"NaN mass", "vehicle: {mass_kg: .NaN}\n" + kTwo + kPairFormation, "vehicle.mass_kg"},
      {"negative radius", kTwo + kPairFormation + "obstacles: [{id: 1, x: 4, y: 4, radius: -0.5}]\n",
       "obstacles[0].radius"},
      {"bounds order", kTwo + kPairFormation + "controller:\n  nested_saturation: {bounds_order: b4_innermost}\n",
       "controller.nested_saturation.bounds_order"},
      {"not yaml", "vehicles: [1, 2\nformation: {\n", "not valid YAML"},
      {"not a mapping", "- just\n- a list\n", "expected a mapping"},
      {"missing formation", kTwo, "formation"},
      {"missing vehicles", kPairFormation, "vehicles"},
      {"leader not member", kTwo + "formation:\n  leader: 3\n  distances: [[0, 2], [2, 0]]\n", "formation"},
  };
  for (const auto& c : cases) {
    const std::string message = error_of(c.yaml);
    EXPECT_NE(message.find(c.field), std::string::npos) << c.label << ": '" << message << "' lacks " << c.field;
    EXPECT_EQ(message.rfind("<test>: ", 0), 0u) << c.label << ": " << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << c.label << ": " << message;
  }
}

TEST(ParseScenario, FieldPathsArePrecise) {
  // Not merely "somewhere in vehicles": the index and key of the offender.
  EXPECT_EQ(error_of("vehicles:\n  - {id: 3, position: [0, 0]}\n  - {id: 3, position: [1, 0]}\n" + kPairFormation)
                .rfind("<test>: vehicles[1].id: ", 0),
            0u);
  EXPECT_EQ(error_of(kTwo + "formation:\n  distances: [[0, 0], [0, 0]]\n").rfind("<test>: formation.distances[0][1]: ", 0),
            0u);
  EXPECT_EQ(error_of(kTwo + kPairFormation + "controller:\n  nested_saturation: {gains: [0, 1, 1, 1]}\n")
                .rfind("<test>: controller.nested_saturation.gains[0]: ", 0),
            0u);
}

// --- corpus of malformed files -----------------------------------------------

// Each file of tests/data/bad_scenarios/ starts with "# expect: <text>", the
// text its error message must contain.
TEST(LoadScenario, CorpusOfBadFilesAllThrowOneLineErrorsNamingTheFile) {
  const std::filesystem::path dir = std::filesystem::path(SWARM_SOURCE_DIR) / "tests/data/bad_scenarios";
  ASSERT_TRUE(std::filesystem::is_directory(dir)) << dir;
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    if (entry.path().extension() == ".yaml") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  EXPECT_GE(files.size(), 20u);
  for (const auto& file : files) {
    std::ifstream in(file);
    std::string first_line;
    std::getline(in, first_line);
    const std::string tag = "# expect: ";
    ASSERT_EQ(first_line.rfind(tag, 0), 0u) << file << " lacks its '# expect:' line";
    const std::string expected = first_line.substr(tag.size());
    try {
      load_scenario(file.string());
      ADD_FAILURE() << file.filename() << " loaded without error";
    } catch (const ScenarioError& e) {
      const std::string message = e.what();
      EXPECT_EQ(message.rfind(file.string() + ": ", 0), 0u) << file.filename() << ": " << message;
      EXPECT_EQ(message.find('\n'), std::string::npos) << file.filename() << ": multi-line message: " << message;
      EXPECT_NE(message.find(expected), std::string::npos) << file.filename() << ": '" << message << "' lacks '"
                                                           << expected << "'";
    } catch (const std::exception& e) {
      ADD_FAILURE() << file.filename() << " threw a non-ScenarioError: " << e.what();
    }
  }
}

TEST(LoadScenario, MissingFileNamesThePath) {
  const std::string path = "/nonexistent/dir/scenario.yaml";
  try {
    load_scenario(path);
    FAIL() << "no error";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path + ": ", 0), 0u) << e.what();
  }
}

TEST(LoadScenario, ShippedPaperScenarioLoads) {
  const std::string path = std::string(SWARM_SOURCE_DIR) + "/deploy/scenarios/paper_delta.yaml";
  const Scenario s = load_scenario(path);
  EXPECT_EQ(s.source, path);
  EXPECT_EQ(s.name, "paper_delta");
}

// --- timeline ------------------------------------------------------------------

TEST(ParseScenario, TimelineEventsParseAndSortByTime) {
  const Scenario s = parse_scenario(kThree + R"(formation:
  distances: [[0, 2, 2], [2, 0, 2], [2, 2, 0]]
goal: {x: 3, y: 2}
obstacles:
  - {id: 1, x: -5, y: -5, radius: 1}
timeline:
  - {at: 30, obstacle_remove: {id: 1}}
  - {at: 10, goal: {x: -3, y: 4}}
  - {at: 20, obstacle_add: {id: 2, x: 6, y: 0, radius: 0.5}}
  - {at: 10, leader: 3}
  - {at: 25, obstacle_move: {id: 2, x: 7, y: 1, radius: 0.6}}
  - {at: 40, formation: {distances: [[0, 3, 3], [3, 0, 3], [3, 3, 0]]}}
  - {at: 50, clear_goal: true}
  - {at: 0, goal: [1, 1]}
)");
  using Kind = TimelineEvent::Kind;
  ASSERT_EQ(s.timeline.size(), 8u);
  const std::vector<double> times{0, 10, 10, 20, 25, 30, 40, 50};
  const std::vector<Kind> kinds{Kind::kGoal,         Kind::kGoal,           Kind::kLeader,    Kind::kObstacleAdd,
                                Kind::kObstacleMove, Kind::kObstacleRemove, Kind::kFormation, Kind::kClearGoal};
  for (std::size_t i = 0; i < times.size(); ++i) {
    EXPECT_DOUBLE_EQ(s.timeline[i].time, times[i]) << i;
    EXPECT_EQ(s.timeline[i].kind, kinds[i]) << i;
  }
  // Equal times keep the file's order (stable): the goal at 10 s came before the leader.
  EXPECT_EQ(s.timeline[0].goal, Vec2(1, 1));
  EXPECT_EQ(s.timeline[1].goal, Vec2(-3, 4));
  EXPECT_EQ(s.timeline[2].leader, 3u);
  EXPECT_EQ(s.timeline[3].obstacle.id, 2u);
  EXPECT_EQ(s.timeline[3].obstacle.center, Vec2(6, 0));
  EXPECT_DOUBLE_EQ(s.timeline[4].obstacle.radius, 0.6);
  EXPECT_EQ(s.timeline[5].obstacle.id, 1u);
  ASSERT_TRUE(s.timeline[6].formation);
  EXPECT_EQ(s.timeline[6].formation->edges.size(), 3u);
  for (const auto& e : s.timeline[6].formation->edges) EXPECT_DOUBLE_EQ(e.distance, 3.0);
  EXPECT_EQ(s.timeline[6].formation->leader, 1u);
}

TEST(ParseScenario, TimelineErrorsNameTheEvent) {
  const std::string base = kTwo + kPairFormation;
  EXPECT_NE(error_of(base + "timeline:\n  - {at: 1}\n").find("timeline[0]"), std::string::npos);
  EXPECT_NE(error_of(base + "timeline:\n  - {at: 1, goal: [0, 0]}\n  - {at: -2, goal: [0, 0]}\n").find("timeline[1].at"),
            std::string::npos);
  EXPECT_NE(error_of(base + "timeline:\n  - {at: 1, teleport: 3}\n").find("timeline[0].teleport"), std::string::npos);
  EXPECT_NE(error_of(base + "timeline:\n  - {at: 1, goal: {x: 1000, y: 0}}\n").find("timeline[0].goal"),
            std::string::npos);
}
}  // namespace
}  // namespace swarm


namespace swarm {
namespace {

// Issue: scenarios that collide at t = 0, and keys yaml-cpp would drop.
const char* kTwoVehicles = R"(
vehicles:
  - {id: 1, position: [0, 0, 0]}
  - {id: 2, position: [POS2]}
formation: {leader: 1, distances: [[0, 2], [2, 0]]}
OBSTACLES
)";

std::string two_vehicles(const std::string& pos2, const std::string& obstacles = "") {
  std::string s = kTwoVehicles;
  s.replace(s.find("POS2"), 4, pos2);
  s.replace(s.find("OBSTACLES"), 9, obstacles);
  return s;
}

TEST(ScenarioStart, VehiclesCloserThanTheCollisionDistanceAreRefused) {
  EXPECT_NO_THROW(parse_scenario(two_vehicles("2, 0, 0"), "<test>"));
  try {
    parse_scenario(two_vehicles("0.2, 0, 0"), "<test>");
    FAIL() << "accepted";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("<test>: vehicles: vehicles 1 and 2 start 0.2 m apart", 0), 0u) << e.what();
  }
}

TEST(ScenarioStart, AVehicleStartingInsideAnObstacleIsRefused) {
  try {
    parse_scenario(two_vehicles("2, 0, 0", "obstacles: [{id: 4, x: 2.1, y: 0, radius: 0.5}]"), "<test>");
    FAIL() << "accepted";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("obstacles: obstacle 4 "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("covers vehicle 2"), std::string::npos) << e.what();
  }
}

TEST(ScenarioStart, AKeyGivenTwiceIsRefused) {
  try {
    parse_scenario(two_vehicles("2, 0, 0", "controller: {altitude_setpoint_m: 2}\ncontroller: {altitude_setpoint_m: 3}"), "<test>");
    FAIL() << "accepted";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("controller: is given twice"), std::string::npos) << e.what();
  }
}

TEST(ScenarioStart, SafetyAndNormalisationAreReadAndChecked) {
  const Scenario s = parse_scenario(two_vehicles("2, 0, 0", "controller: {gain_normalisation: none, safety: {safe_distance_m: 0.8, lookahead_s: 0.5, braking_deceleration_m_s2: 0.7}}"));
  EXPECT_EQ(s.controller.gain_normalisation, GainNormalisation::kNone);
  EXPECT_DOUBLE_EQ(s.controller.safety.braking_deceleration, 0.7);
  EXPECT_DOUBLE_EQ(s.controller.safety.safe_distance, 0.8);
  EXPECT_DOUBLE_EQ(s.controller.safety.lookahead, 0.5);
  EXPECT_TRUE(s.controller.safety.enabled);
  EXPECT_THROW(parse_scenario(two_vehicles("2, 0, 0", "controller: {safety: {safe_distance_m: 0.2}}")), ScenarioError)
      << "a safe distance below the collision distance";
  EXPECT_THROW(parse_scenario(two_vehicles("2, 0, 0", "controller: {gain_normalisation: sqrt}")), ScenarioError);
  EXPECT_THROW(parse_scenario(two_vehicles("2, 0, 0", "controller: {safety: {braking_deceleration_m_s2: -1}}")), ScenarioError);
}

TEST(ScenarioStart, BendingIsOnByDefaultReadAndChecked) {
  const Scenario d = parse_scenario(two_vehicles("2, 0, 0"));
  EXPECT_TRUE(d.controller.bending.enabled);
  EXPECT_DOUBLE_EQ(d.controller.bending.gain, 2.0);
  const Scenario s = parse_scenario(two_vehicles(
      "2, 0, 0", "controller: {bending: {enabled: false, gain: 1.5, saturation_m: 0.3, trust: 0.5, collinear_tolerance: 1e-5}}"));
  EXPECT_FALSE(s.controller.bending.enabled);
  EXPECT_DOUBLE_EQ(s.controller.bending.gain, 1.5);
  EXPECT_DOUBLE_EQ(s.controller.bending.saturation_m, 0.3);
  EXPECT_DOUBLE_EQ(s.controller.bending.trust, 0.5);
  EXPECT_DOUBLE_EQ(s.controller.bending.collinear_tolerance, 1e-5);
  for (const char* bad : {"{gain: 0}", "{gain: -1}", "{gain: .nan}", "{saturation_m: 0}", "{trust: -0.1}",
                          "{collinear_tolerance: 0.5}", "{collinear_tolerance: 0}", "{stiffness: 1}", "{enabled: maybe}"}) {
    SCOPED_TRACE(bad);
    try {
      parse_scenario(two_vehicles("2, 0, 0", std::string("controller: {bending: ") + bad + "}"), "<test>");
      FAIL() << "accepted";
    } catch (const ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find("controller.bending"), std::string::npos) << e.what();
    }
  }
}

TEST(ScenarioStart, TheLawIsThePapersUnlessNamedAndItsKeysAreChecked) {
  EXPECT_EQ(parse_scenario(two_vehicles("2, 0, 0")).controller.law, ControlLawKind::kPaper);
  EXPECT_EQ(parse_scenario(two_vehicles("2, 0, 0", "controller: {law: paper}")).controller.law, ControlLawKind::kPaper);
  const Scenario s = parse_scenario(two_vehicles(
      "2, 0, 0", "controller: {law: flocking, flocking: {lattice_distance_m: 2.5, range_ratio: 1.3, sigma_epsilon: 0.2, "
                 "bump_alpha: 0.3, bump_beta: 0.8, phi_a: 2, phi_b: 4, c1_alpha: 0.5, c2_alpha: 0.7, c1_beta: 2, "
                 "c2_beta: 0.5, c1_gamma: 0.3, c2_gamma: 0.2, obstacle_distance_ratio: 0.5, "
                 "displacement_per_acceleration_s2: 0.8}}"));
  EXPECT_EQ(s.controller.law, ControlLawKind::kFlocking);
  const FlockingParams& f = s.controller.flocking;
  EXPECT_DOUBLE_EQ(f.lattice_distance, 2.5);
  EXPECT_DOUBLE_EQ(f.range_ratio, 1.3);
  EXPECT_DOUBLE_EQ(f.sigma_epsilon, 0.2);
  EXPECT_DOUBLE_EQ(f.bump_alpha, 0.3);
  EXPECT_DOUBLE_EQ(f.bump_beta, 0.8);
  EXPECT_DOUBLE_EQ(f.phi_a, 2);
  EXPECT_DOUBLE_EQ(f.phi_b, 4);
  EXPECT_DOUBLE_EQ(f.c1_alpha, 0.5);
  EXPECT_DOUBLE_EQ(f.c2_alpha, 0.7);
  EXPECT_DOUBLE_EQ(f.c1_beta, 2);
  EXPECT_DOUBLE_EQ(f.c2_beta, 0.5);
  EXPECT_DOUBLE_EQ(f.c1_gamma, 0.3);
  EXPECT_DOUBLE_EQ(f.c2_gamma, 0.2);
  EXPECT_DOUBLE_EQ(f.obstacle_distance_ratio, 0.5);
  EXPECT_DOUBLE_EQ(f.displacement_per_acceleration, 0.8);
  // Each bad input names its field.
  const std::pair<const char*, const char*> bad[] = {
      {"{law: vicsek}", "controller.law"},
      {"{law: 3}", "controller.law"},
      {"{flocking: {lattice_distance_m: 2}}", "controller.flocking"},  // given while the law is the paper's
      {"{law: flocking, flocking: {spacing: 2}}", "controller.flocking.spacing"},
      {"{law: flocking, flocking: {lattice_distance_m: 0}}", "controller.flocking.lattice_distance_m"},
      {"{law: flocking, flocking: {bump_alpha: 1}}", "controller.flocking.bump_alpha"},
      {"{law: flocking, flocking: {bump_beta: 0}}", "controller.flocking.bump_beta"},
      {"{law: flocking, flocking: {phi_a: 6, phi_b: 5}}", "controller.flocking.phi_a"},
      {"{law: flocking, flocking: {range_ratio: 0.9}}", "controller.flocking.range_ratio"},
      {"{law: flocking, flocking: {c2_gamma: -1}}", "controller.flocking.c2_gamma"},
      {"{law: flocking, flocking: {c1_alpha: .nan}}", "controller.flocking.c1_alpha"},
  };
  for (const auto& [yaml, field] : bad) {
    SCOPED_TRACE(yaml);
    try {
      parse_scenario(two_vehicles("2, 0, 0", std::string("controller: ") + yaml), "<test>");
      FAIL() << "accepted";
    } catch (const ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("<test>: ") + field + ":"), std::string::npos) << e.what();
    }
  }
}

TEST(ScenarioStart, AnObstacleAddedOnAFlyingVehicleIsRefused) {
  Scenario sc = parse_scenario(two_vehicles("2, 0, 0"));
  Mission m = mission_from_scenario(sc);
  TimelineEvent add;
  add.kind = TimelineEvent::Kind::kObstacleAdd;
  add.obstacle = {7, {5.0, 5.2}, 0.5};
  const std::vector<std::pair<VehicleId, Vec2>> positions{{1, {0, 0}}, {2, {5.1, 5.0}}};
  const auto problems = apply_event(m, add, sc.world.limits, sc.vehicle_ids(), positions);
  ASSERT_FALSE(problems.empty());
  EXPECT_NE(problems.front().find("covers vehicle 2"), std::string::npos) << problems.front();
  EXPECT_TRUE(m.obstacles.empty()) << "the mission is unchanged";
  add.obstacle.center = {8.0, 8.0};
  EXPECT_TRUE(apply_event(m, add, sc.world.limits, sc.vehicle_ids(), positions).empty());
}


// --- docs/scenarios.md, the reference page, against the loader ---------------

std::string reference_page() {
  std::ifstream in(std::string(SWARM_SOURCE_DIR) + "/docs/scenarios.md");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The keys of the page's reference tables: rows "| `world.limits.x` | ..." after "## Reference".
std::set<std::string> keys_on_page(const std::string& page) {
  std::set<std::string> keys;
  std::istringstream lines(page.substr(page.find("\n## Reference")));
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("| `", 0) != 0) continue;
    const std::size_t end = line.find('`', 3);
    if (end != std::string::npos) keys.insert(line.substr(3, end - 3));
  }
  return keys;
}

// The page's ```yaml blocks: each is a whole scenario.
std::vector<std::string> yaml_blocks(const std::string& page) {
  std::vector<std::string> blocks;
  for (std::size_t start = page.find("```yaml\n"); start != std::string::npos; start = page.find("```yaml\n", start)) {
    start += 8;
    const std::size_t end = page.find("```", start);
    blocks.push_back(page.substr(start, end - start));
    start = end;
  }
  return blocks;
}

TEST(ScenarioReference, PageListsExactlyTheKeysTheLoaderAccepts) {
  const std::string page = reference_page();
  ASSERT_NE(page.find("\n## Reference"), std::string::npos) << "docs/scenarios.md has no '## Reference' section";
  const std::set<std::string> documented = keys_on_page(page);
  const std::vector<std::string> accepted_list = scenario_keys();
  const std::set<std::string> accepted(accepted_list.begin(), accepted_list.end());
  EXPECT_GT(accepted.size(), 90u);  // the table is the loader's whole vocabulary
  for (const auto& key : accepted) EXPECT_TRUE(documented.count(key)) << key << ": accepted by the loader, not on docs/scenarios.md";
  for (const auto& key : documented) EXPECT_TRUE(accepted.count(key)) << key << ": on docs/scenarios.md, refused by the loader";
}

// Every key the table names is one the loader acts on: a misspelt neighbour of it is refused.
TEST(ScenarioReference, LoaderRefusesKeysOutsideTheTable) {
  EXPECT_NE(error_of(kMinimal + "world: {physics_rate: 1000}\n").find("world.physics_rate: unknown key"), std::string::npos);
  EXPECT_NE(error_of(kMinimal + "controller: {safety: {enable: false}}\n").find("controller.safety.enable: unknown key"),
            std::string::npos);
  EXPECT_NE(error_of(kMinimal + "timeline:\n  - {at: 1, obstacle_remove: {id: 1, x: 0}}\n")
                .find("timeline[0].obstacle_remove.x: unknown key (allowed here: id)"),
            std::string::npos);
}

TEST(ScenarioReference, EveryYamlBlockOnThePageLoadsAndTheTemplateNamesEveryKey) {
  const std::string page = reference_page();
  const std::vector<std::string> blocks = yaml_blocks(page);
  ASSERT_GE(blocks.size(), 2u) << "the template and the worked example";
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    try {
      parse_scenario(blocks[i], "docs/scenarios.md yaml block " + std::to_string(i + 1));
    } catch (const ScenarioError& e) {
      ADD_FAILURE() << e.what();
    }
  }
  // The template (the first block) shows every key, some commented out.
  for (const std::string& key : scenario_keys()) {
    const std::string last = key.substr(key.find_last_of(".]") == std::string::npos ? 0 : key.find_last_of(".]") + 1);
    EXPECT_NE(blocks.front().find(last + ":"), std::string::npos) << key << " missing in the template";
  }
}

TEST(ParseScenario, YawIsRadiansWithinPlusMinusPi) {
  const std::string two = "formation:\n  distances: [[0, 2], [2, 0]]\nvehicles:\n  - {id: 1, position: [0, 0]}\n";
  EXPECT_DOUBLE_EQ(parse_scenario(two + "  - {id: 2, position: [2, 0], yaw: -3.14159}\n").vehicles[1].initial.euler.z(),
                   -3.14159);
  EXPECT_NE(error_of(two + "  - {id: 2, position: [2, 0], yaw: 3.2}\n").find("vehicles[1].yaw: is in radians"),
            std::string::npos);
}

TEST(ScenarioSummary, NamesWhatTheFileFlies) {
  const Scenario s = parse_scenario(R"(
name: four
vehicles:
  - {id: 7, position: [6, 0]}
  - {id: 1, position: [0, 0]}
  - {id: 2, position: [2, 0]}
  - {id: 3, position: [4, 0]}
formation: {shape: line, spacing: 2}
goal: [10, 1]
obstacles:
  - {id: 4, x: 5, y: 5, radius: 0.5}
timeline:
  - {at: 30, clear_goal: true}
)", "four.yaml");
  const std::string text = scenario_summary(s);
  for (const char* part : {"four.yaml: valid scenario 'four'", "4 (ids 1-3, 7)", "'line', 4 members, leader 1",
                           "goal         (10, 1)", "4 at (5, 5) r 0.5 m", "at 30 s: goal cleared",
                           "120 s simulated at most"})
    EXPECT_NE(text.find(part), std::string::npos) << part << " missing in:\n" << text;
}

}  // namespace
}  // namespace swarm
