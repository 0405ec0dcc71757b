#pragma once
// One agent's control cycle: the total force of eq. (26) from the potential
// field, then nested saturation for pitch (49) and roll (57), PD altitude (27)
// and yaw (28). Pure: the caller owns every input and keeps any state.
#include <optional>
#include <vector>

#include "core/altitude_yaw.hpp"
#include "core/flocking.hpp"
#include "core/formation.hpp"
#include "core/nested_saturation.hpp"
#include "core/potential_field.hpp"
#include "core/quadrotor_dynamics.hpp"
#include "core/safety_filter.hpp"

namespace swarm {

// Which law turns an agent's inputs into its force (core/control_law.hpp,
// docs/laws.md): the paper's potential field, or Olfati-Saber's flocking.
// Both fly the force through the safety layer and the loops below.
enum class ControlLawKind { kPaper, kFlocking };

struct ControllerConfig {
  ControlLawKind law = ControlLawKind::kPaper;
  FlockingParams flocking;          // controller.flocking; used by ControlLawKind::kFlocking
  NestedSaturationParams position;  // shared by pitch and roll (Table I)
  AltitudeParams altitude;
  YawParams yaw;
  ObstacleGains obstacle;
  // Between the force and the position loop: keeps every pair and every
  // obstacle apart (core/safety_filter.hpp, docs/safety.md). On by default.
  SafetyFilterParams safety;
  // How K_ij scales with the formation's graph (core/formation.hpp,
  // docs/formation_stability.md); the identity for the paper's delta.
  GainNormalisation gain_normalisation = GainNormalisation::kDegree;
  // Stiffness across straight rows of vehicles (core/formation_bending.hpp,
  // docs/safety.md); inactive for formations without one (the paper's delta).
  BendingParams bending;
  double altitude_setpoint = 1.0;   // z_d of eq. (27), m
  VehicleParams vehicle;            // m, g the laws assume
};

struct Neighbour {
  VehicleId id = 0;
  Vec2 position = Vec2::Zero();  // m
  // false: its agent is lost (vehicle in failsafe): no formation pull, only
  // collision avoidance.
  bool cooperative = true;
};

struct PairError {
  VehicleId neighbour = 0;
  double error = 0.0;  // L~_ij = L_ijd - L_ij, m (eq. 16)
};

struct ForceBreakdown {
  Vec2 formation = Vec2::Zero();  // sum of f_ij over constrained cooperative neighbours (19)
  Vec2 avoidance = Vec2::Zero();  // repulsion from unconstrained or lost neighbours
  Vec2 bending = Vec2::Zero();    // across straight rows (core/formation_bending.hpp)
  Vec2 goal = Vec2::Zero();       // f_ig (20)-(22)
  Vec2 obstacle = Vec2::Zero();   // sum of clamped F_rep (25)
  Vec2 total = Vec2::Zero();      // F_i of eq. (26); after agent_cycle: filtered by the safety layer
  Vec2 safety = Vec2::Zero();     // what the safety layer added to F_i (zero while it is inactive)
  std::uint32_t safety_active = 0;  // constraints binding this cycle
  std::vector<PairError> errors;  // one per constrained neighbour seen
};

// Eq. (26). `neighbours` may hold the vehicle itself (skipped) and vehicles
// outside the formation (avoided). `goal` empty: no goal term.
ForceBreakdown total_force(const Vec2& self, const std::vector<Neighbour>& neighbours,
                           const LocalFormation& formation, const std::optional<Vec2>& goal,
                           const std::vector<Obstacle>& obstacles, const ObstacleGains& obstacle_gains);

// Eqs. (27), (28), (49)-(50), (56)-(57): the command for one vehicle.
QuadInput position_control(const QuadState& self, const Vec2& force, const ControllerConfig& config);

// Level hover at `hold_altitude`: what an agent (or the simulator's failsafe)
// commands when it cannot trust its inputs. Attitude PD to zero, eq. (27) in z.
QuadInput level_hover(const QuadState& self, double hold_altitude, const ControllerConfig& config);

// Brake to a hover at `hold_altitude`: the simulator's failsafe for a vehicle
// whose agent is lost. The model has no drag, so level_hover would keep the
// speed the vehicle had. This is eqs. (49)-(57) with a zero force: the nested
// saturation takes velocity and attitude to zero, and the vehicle stops where
// its speed lets it (1.7 m from 1 m/s, 4.0 m from 2 m/s with Table I). Always in Teel's order,
// which is globally stable from any speed (docs/corrections.md section 5),
// whatever order the scenario flies.
QuadInput brake_to_hover(const QuadState& self, double hold_altitude, const ControllerConfig& config);

}  // namespace swarm
