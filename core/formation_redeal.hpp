#pragma once
// The mission keeper's re-deal of a stalled shape (docs/safety.md, "Re-deal
// on stall"). A distance-only formation (eqs. 16-19) fixes its shape only up
// to which vehicle holds which point; from scattered starts, or when the safety
// layer keeps a vehicle from crossing the crowd to its point, the potential
// field can stop in a wrong arrangement (a permutation, or part of the shape
// mirrored) that no pair force leaves. The points were dealt from the starts
// (assign_to_positions); when the formation has stopped improving they are
// dealt again from where the vehicles are now, and the swarm converges from
// there. Only formations made from a named shape (Formation::layout) are
// re-dealt: the paper's explicit distance matrices never are. Pure: the
// mission keeper (core/mission_keeper.hpp, in sim_world and the in-process
// runner) owns the watch and applies the formation it returns as a new
// formation revision.
#include <optional>
#include <utility>
#include <vector>

#include "core/constants.hpp"
#include "core/formation.hpp"

namespace swarm {

struct RedealParams {
  double stall_s = 20.0;        // no progress for this long: re-deal (0: never)
  double min_error_m = 0.1;     // below this max pair error the shape is forming, not stalled
  double progress = 0.1;        // a drop of this fraction of the max pair error counts as progress
  double min_gain = 0.25;       // the re-dealt formation must cut the max pair error by this fraction
  double check_period_s = 1.0;  // how often the keeper looks (the same ticks in every runner)
  bool densify = true;          // a stalled sparse shape no re-deal helps gets every pair bound
};

// Max |L_ijd - L_ij| over the formation's edges, planar, m (eq. 16); 0 if a
// member has no position.
double max_pair_error(const Formation& formation, const std::vector<std::pair<VehicleId, Vec2>>& positions);

class RedealWatch {
 public:
  explicit RedealWatch(const RedealParams& params = {}) : params_(params) {}
  // The mission changed (formation, goal or obstacles): progress is measured afresh from `time`.
  void restart(double time);
  // At every tick, before the agents look. The re-dealt formation when one is due.
  std::optional<Formation> update(double time, const Formation& formation,
                                  const std::vector<std::pair<VehicleId, Vec2>>& positions);
  // Whether update() would look at `time` (lets a keeper skip gathering positions in between).
  bool due(double time) const { return params_.stall_s > 0.0 && time + kTimeEpsilon_s >= next_check_; }
  int redeals() const { return redeals_; }
  int densified() const { return densified_; }

 private:
  RedealParams params_;
  double next_check_ = 0.0;
  double best_error_ = -1.0;  // < 0: not measured since the last restart
  double best_since_ = 0.0;   // time the best error was last improved on by `progress`
  int redeals_ = 0;
  int densified_ = 0;
};

}  // namespace swarm
