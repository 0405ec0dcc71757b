#pragma once
// sim_world's realtime pacer: ticks on absolute wall-clock deadlines, and the
// real-time factor measured over windows of >= 1 s of wall time (both
// clocks; only the realtime clock warns about and counts slow windows).
//
// A tick that starts more than one period late moves the schedule to now:
// simulated time slips behind the wall clock (the factor drops below the
// requested one, as in Gazebo) instead of the missed ticks running back to
// back. A burst would advance simulated time in milliseconds of wall time, so
// every command would look stale in simulated time and every vehicle would
// enter failsafe at once (a 0.8 s stall did exactly that); and agents would
// see their latency grow in simulated time. The sleep is absolute
// (clock_nanosleep TIMER_ABSTIME, process/pacing.hpp): sleep_until sleeps
// (deadline - now) relatively, and a preemption between the two moves the
// tick by its length. Not thread-safe: the node's mutex guards it.
#include <chrono>
#include <cstdint>
#include <limits>

namespace swarm {

// A realtime run slower than this fraction of the requested factor over a 1 s
// window is warned about and counted (slow_windows).
constexpr double kSlowFactor = 0.95;

class RealtimePacer {
 public:
  using Clock = std::chrono::steady_clock;
  // `tick_period_s`: simulated s per tick; `requested_factor`: simulated s per
  // wall s; `realtime`: the realtime clock (slow windows warned and counted).
  RealtimePacer(double tick_period_s, double requested_factor, bool realtime);

  // Tick 0 starts at `now`, at simulated time `sim_time`: the schedule and the first window.
  void start(Clock::time_point now, double sim_time);
  // Realtime: sleeps to the next tick's deadline, then accounts its start.
  void pace();
  // The next tick's deadline (the schedule one period on); pace() sleeps to it.
  Clock::time_point next_deadline();
  // The tick whose deadline was last given started at `now`: late ticks,
  // slip and catch-up bursts; more than a period late moves the schedule to `now`.
  void started(Clock::time_point now);
  // Once per tick, at `sim_time`: closes the window once >= 1 s of wall time
  // has passed (its factor; a realtime one below kSlowFactor x the requested
  // factor is counted and warned about, at most every 10 s).
  void update_factor(Clock::time_point now, double sim_time);

  double window_factor() const { return window_factor_; }          // the latest window's (0: none yet)
  double min_window_factor() const { return min_window_factor_; }  // NaN: no window closed
  std::uint64_t slow_windows() const { return slow_windows_; }
  std::uint64_t late_ticks() const { return late_ticks_; }  // started late by > 1 period (the schedule slipped)
  double slipped_s() const { return slipped_s_; }           // wall s the schedule slipped
  std::uint64_t longest_burst() const { return longest_burst_; }  // the longest run of ticks > half a period behind

 private:
  const Clock::duration wall_period_;
  const double requested_factor_;
  const bool realtime_;
  Clock::time_point next_wall_{};
  std::uint64_t late_ticks_ = 0;
  double slipped_s_ = 0.0;
  std::uint64_t behind_run_ = 0;  // consecutive ticks started > half a period behind schedule
  std::uint64_t longest_burst_ = 0;
  Clock::time_point window_start_wall_{};
  double window_start_sim_ = 0.0;
  double window_factor_ = 0.0;
  double min_window_factor_ = std::numeric_limits<double>::quiet_NaN();
  std::uint64_t slow_windows_ = 0;
  Clock::time_point last_slow_warning_{};
};

}  // namespace swarm
