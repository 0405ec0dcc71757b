// A minimal agent with its own law: linear springs to the formation's
// neighbours, a bounded pull of the leader to the goal, then the project's
// safety layer and the formation paper's position, altitude and yaw loops.
// Everything else (flags, DDS, lockstep, statuses) is the stock agent's.
#include <algorithm>
#include <memory>

#include "agents/agent_main.hpp"
#include "core/control_law.hpp"

namespace {

class SpringLaw final : public swarm::ControlLaw {
 public:
  explicit SpringLaw(const swarm::ControllerConfig& config) : config_(config) {}

  swarm::AgentCycleResult compute(const swarm::AgentView& view) const override {
    swarm::AgentCycleResult out;
    const swarm::VehicleSnapshot* me = swarm::find_snapshot(view.self, view.vehicles);
    if (!me) return out;
    out.self_found = true;
    const swarm::Vec2 q = me->state.position.head<2>();
    for (const swarm::VehicleSnapshot& v : view.vehicles) {
      const auto& edges = view.formation.constrained;
      const auto edge = std::find_if(edges.begin(), edges.end(), [&](const auto& e) { return e.id == v.id; });
      if (v.id == view.self || edge == edges.end()) continue;
      const swarm::Vec2 to_j = v.state.position.head<2>() - q;
      const double distance = to_j.norm();
      if (distance < 1e-9) continue;
      out.forces.formation += kSpring * (distance - edge->distance) * to_j / distance;  // F = k (L - L_d) e_ij
      out.forces.errors.push_back({v.id, edge->distance - distance});
    }
    if (view.goal && view.formation.is_leader) {
      const swarm::Vec2 to_goal = *view.goal - q;
      out.forces.goal = to_goal.norm() > kGoalPull ? swarm::Vec2(to_goal.normalized() * kGoalPull) : to_goal;
    }
    out.forces.total = out.forces.formation + out.forces.goal;
    swarm::apply_safety_layer(view.self, *me, view.vehicles, view.obstacles, config_, out.forces);
    out.command = swarm::position_control(me->state, out.forces.total, config_);
    return out;
  }

 private:
  static constexpr double kSpring = 0.8;    // m of F per m of distance error
  static constexpr double kGoalPull = 2.0;  // m, the leader's largest pull to the goal
  const swarm::ControllerConfig config_;
};

}  // namespace

int main(int argc, char** argv) {
  return swarm::agent_main(
      argc, argv, [](const swarm::Scenario& s) { return std::make_shared<SpringLaw>(s.controller); },
      "my_law_agent: the stock agent flying examples/my_law's spring law (docs/extending.md)");
}
