#pragma once
// What `ground_station serve` shows, DDS-free: the latest swarm state with
// its formation metrics, a history of the error curves, each agent's health,
// the event list and the mission, turned into the JSON of the HTTP API
// (docs/dashboard.md). The API's request bodies are read by
// request_from_json (ground_station/injection.hpp), the table the CLI reads
// too, so a change from the page is checked exactly as `ground_station goal
// ...` checks it.
#include <cstdint>
#include <deque>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "core/agent_cycle.hpp"
#include "core/formation_metrics.hpp"
#include "core/mission.hpp"
#include "core/world.hpp"

namespace swarm {

// One agent's health, from its latest status (AgentStatus, idl/swarm.idl).
struct AgentHealth {
  double sim_time = 0;          // s
  double loop_period = 0;       // wall s between its cycles
  double state_age = 0;         // wall s from state publication to use
  std::uint32_t neighbours_lost = 0;
  std::uint64_t rejects = 0;    // mission samples it refused
  std::uint64_t overruns = 0;   // cycles past their deadline
  bool failsafe_hold = false;
  double received_wall_s = 0;   // when it arrived (the model's wall clock, s)
};

// What a state's JSON carries. GET /api/state: all of it. The page's stream
// (GET /api/stream) leaves out what the page does not draw every frame:
// velocities (never drawn) and, in most states, the agents' health (the page
// rebuilds its table twice a second); and it sends the pair errors as one
// flat array, their ids only when they changed. At 256 vehicles that is 15 kB
// of the full state's 89 kB.
struct StateParts {
  bool velocity = true;
  bool health = true;  // false: "health": null
  // null: errors.pairs [[i, j, L_ijd, L_ijd - L_ij]]. Otherwise errors.pair_errors
  // [L_ijd - L_ij, ...] in the order of errors.pair_ids [i, j, i, j, ...], and
  // pair_ids only when *pairs_sent differs from the model's pairs_version
  // (then *pairs_sent is set to it): a stream sends the ids once per change.
  std::uint64_t* pairs_sent = nullptr;
};

class DashboardModel {
 public:
  // settle_tolerance: m, the line drawn on the error plot (scenario run.settle_tolerance_m).
  explicit DashboardModel(double settle_tolerance = 0.05, std::size_t max_events = 500);

  // All inputs take `wall_s`, a monotonic wall clock in seconds, so that the
  // model needs no clock of its own (and tests drive it).
  void set_world(const WorldView& world);  // swarm/world_info received
  void set_controls(bool enabled, const std::string& reason);
  // A new mission (any revision changed): logged as an event with its revisions.
  void set_mission(const Mission& mission, double wall_s);
  // One simulator state: metrics against the current mission, the history
  // sampled every kHistoryStep_s of simulated time.
  void on_state(double sim_time, std::uint64_t tick, bool lockstep, double real_time_factor,
                const std::vector<VehicleSnapshot>& vehicles, double wall_s);
  void on_status(VehicleId id, const AgentHealth& health);
  void add_event(double sim_time, const std::string& kind, const std::string& text, double wall_s);

  Mission mission() const;
  bool has_state() const;
  double sim_time() const;  // s, of the latest state (0 before any)
  // GET /api/state, /api/events?since=N, /api/mission, /api/history.
  std::string state_json(double wall_s, const StateParts& parts = StateParts{}) const;
  std::string events_json(std::uint64_t since) const;
  std::string mission_json() const;
  std::string history_json() const;

  static constexpr double kHistoryStep_s = 0.1;     // sim s between history points
  static constexpr std::size_t kHistoryPoints = 6000;  // 600 s of simulated time

 private:
  struct Event {
    std::uint64_t seq;
    double sim_time;
    std::string kind, text;
  };
  struct HistoryPoint {
    double t, max_error, rms_error, min_separation;
  };
  mutable std::mutex mutex_;
  double settle_tolerance_;
  std::size_t max_events_;
  WorldView world_;
  bool world_known_ = false;
  bool controls_enabled_ = false;
  std::string controls_reason_ = "no swarm found yet";
  Mission mission_;
  bool have_mission_ = false;
  std::vector<VehicleSnapshot> vehicles_;
  FormationMetrics metrics_;
  bool have_state_ = false;
  double sim_time_ = 0, real_time_factor_ = 0, state_wall_s_ = 0;
  std::uint64_t tick_ = 0, states_seen_ = 0;
  std::uint64_t pairs_version_ = 0;  // + 1 whenever the ids of metrics_.pairs change
  bool lockstep_ = false;
  std::deque<HistoryPoint> history_;
  std::map<VehicleId, AgentHealth> health_;
  std::deque<Event> events_;
  std::uint64_t next_seq_ = 1;
};

// {"error": message, "problems": [...]} for a 4xx/5xx answer.
std::string error_json(const std::string& message, const std::vector<std::string>& problems = {});

}  // namespace swarm
