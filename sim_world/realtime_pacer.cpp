#include "sim_world/realtime_pacer.hpp"

#include <algorithm>

#include <spdlog/spdlog.h>

#include "process/pacing.hpp"

namespace swarm {

RealtimePacer::RealtimePacer(double tick_period_s, double requested_factor, bool realtime)
    : wall_period_(std::chrono::duration_cast<Clock::duration>(
          std::chrono::duration<double>(tick_period_s / requested_factor))),
      requested_factor_(requested_factor),
      realtime_(realtime) {}

void RealtimePacer::start(Clock::time_point now, double sim_time) {
  next_wall_ = now;
  window_start_wall_ = now;
  window_start_sim_ = sim_time;
}

void RealtimePacer::pace() {
  process::sleep_until(next_deadline());
  started(Clock::now());
}

RealtimePacer::Clock::time_point RealtimePacer::next_deadline() {
  next_wall_ += wall_period_;
  return next_wall_;
}

void RealtimePacer::started(Clock::time_point now) {
  const auto late = now - next_wall_;
  behind_run_ = late > wall_period_ / 2 ? behind_run_ + 1 : 0;
  longest_burst_ = std::max(longest_burst_, behind_run_);
  if (late > wall_period_) {
    ++late_ticks_;
    slipped_s_ += std::chrono::duration<double>(late).count();
    next_wall_ = now;
  }
}

void RealtimePacer::update_factor(Clock::time_point now, double sim_time) {
  const double wall = std::chrono::duration<double>(now - window_start_wall_).count();
  if (wall < 1.0) return;
  window_factor_ = (sim_time - window_start_sim_) / wall;
  if (!(min_window_factor_ <= window_factor_)) min_window_factor_ = window_factor_;
  window_start_wall_ = now;
  window_start_sim_ = sim_time;
  if (!realtime_ || window_factor_ >= kSlowFactor * requested_factor_) return;
  ++slow_windows_;
  if (slow_windows_ == 1 || now - last_slow_warning_ > std::chrono::seconds(10)) {
    spdlog::warn("t={:.2f} simulator slower than real time: factor {:.2f} over the last {:.1f} s (asked {:.2f}); {} "
                 "late ticks, {:.2f} s slipped so far. Simulated time slips (no catch-up burst); the machine is "
                 "overloaded",
                 sim_time, window_factor_, wall, requested_factor_, late_ticks_, slipped_s_);
    last_slow_warning_ = now;
  }
}

}  // namespace swarm
