#pragma once
// Formation error metrics the ground station logs (the paper's Figs. 6 and 8)
// and the settle times. Pure.
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "core/formation.hpp"

namespace swarm {

struct PairMetric {
  VehicleId id_i = 0, id_j = 0;
  double desired = 0;   // L_ijd, m
  double distance = 0;  // L_ij (planar, as eq. 15), m
  double error = 0;     // L~_ij = L_ijd - L_ij, m (eq. 16)
};

struct FormationMetrics {
  std::vector<PairMetric> pairs;  // formation edges whose two vehicles are present, edge order
  double max_error = 0;           // max |L~_ij|, m
  double rms_error = 0;           // sqrt(mean L~_ij^2), m
  double goal_error = std::numeric_limits<double>::quiet_NaN();  // |xi_leader - xi_g| (planar), m; NaN: no goal
  double min_separation = std::numeric_limits<double>::infinity();  // min 3-D distance over all vehicle pairs, m
  double min_obstacle_clearance = std::numeric_limits<double>::infinity();  // min planar clearance, m
  // False when a formation edge's vehicle (or, with a goal, the leader) is not
  // in the sample: the errors above then cover only part of the formation.
  bool complete = true;
};

// positions: vehicle id -> 3-D position (m).
FormationMetrics compute_metrics(const std::map<VehicleId, Eigen::Vector3d>& positions, const Formation& formation,
                                 const std::optional<Vec2>& goal, const std::vector<Obstacle>& obstacles);

// Settle time at a threshold: the last time the max pair error exceeded it
// (a formation that crosses the threshold again has not settled yet). Caller
// owns it and feeds every sample in time order.
struct SettleTracker {
  std::vector<double> thresholds{0.1, 0.05};  // m
  std::vector<double> last_exceeded;           // sim s; NaN: never exceeded
  double first_time = std::numeric_limits<double>::quiet_NaN();
  void update(double time, double max_error);
  // The settle time for thresholds[i]: last exceed time (or the first sample
  // time if never exceeded). NaN before any sample.
  double settle_time(std::size_t i) const;
};

}  // namespace swarm

namespace swarm {

// "Settled": max pair error and leader goal error (when there is a goal) both
// within `tolerance` for `hold` seconds without a break, on complete samples
// only (a sample without the formation's vehicles says nothing about it).
struct ConvergenceDetector {
  double tolerance = 0.05;  // m
  double hold = 3.0;        // s
  double within_since = std::numeric_limits<double>::quiet_NaN();
  // Returns true once settled (and stays true while the condition holds).
  bool update(double time, const FormationMetrics& metrics);
};

}  // namespace swarm

namespace swarm {

// The statistics of one run, from its samples in time order: one
// implementation for the in-process runner (core/inprocess_run.cpp) and the
// recorder (ground_station record, summary.json), so both report the same
// numbers for the same run. Fed one FormationMetrics per state sample.
//
// Settling (ConvergenceDetector: tolerance held for `hold` s) can happen more
// than once: a mission change or a disturbance breaks it, and the swarm
// settles again. The three settle fields keep that apart:
//   first_settled_at  the first time the detector said settled,
//   settled_at        the latest time it said settled after not having been
//                     (equals first_settled_at unless settling broke),
//   settled           its verdict at the latest sample: at the end of a run,
//                     whether the swarm was settled when the run ended.
// Times are sim s; NaN: not (yet) settled. A detector verdict is "settled"
// at the sample that completes the hold, not at the start of the hold.
struct RunStatistics {
  RunStatistics() = default;
  RunStatistics(double settle_tolerance, double settle_hold_s) : detector{settle_tolerance, settle_hold_s} {}

  // Returns the detector's verdict for this sample (the new `settled`).
  bool update(double time, const FormationMetrics& metrics);

  std::uint64_t sample_count = 0;
  SettleTracker settle;             // settle_time(0): 0.1 m, settle_time(1): 0.05 m
  ConvergenceDetector detector;
  bool settled = false;
  double first_settled_at = std::numeric_limits<double>::quiet_NaN();
  double settled_at = std::numeric_limits<double>::quiet_NaN();
  std::uint64_t times_settled = 0;  // how often the detector went from not settled to settled
  // Minima over all samples, m. 1e9: no sample (separation) or no obstacle
  // (clearance); summary.json writes the latter as null.
  double min_separation = 1e9;
  double min_obstacle_clearance = 1e9;
  FormationMetrics final_metrics;   // of the latest sample
};

}  // namespace swarm
