#pragma once
// The progress part of a live line: simulated time against the total, the
// speed (simulated s per wall s since the first line) and the wall time
// left at that speed. sim_world's progress line and the recorder's live line
// both start with it. DDS-free.
#include <chrono>
#include <optional>
#include <string>

namespace swarm {

// "t=  12.00 / 120.00 s (10%)  41.3x real time  2.6 s wall left" (total > 0),
// "t=  12.00 s  41.3x real time" (total 0: no end known). The speed and the
// time left are left out while wall_elapsed_s is 0 (the first line).
// sim_elapsed_s and wall_elapsed_s: since the first line, s.
std::string progress_text(double sim_time_s, double total_sim_s, double sim_elapsed_s, double wall_elapsed_s);

// "2.6 s", "4 min 05 s", "1 h 02 min": a wall duration for a person.
std::string wall_duration_text(double seconds);

// Keeps the first line's simulated and wall time for progress_text.
class ProgressMeter {
 public:
  using Clock = std::chrono::steady_clock;
  explicit ProgressMeter(double total_sim_s) : total_sim_s_(total_sim_s) {}
  std::string line(double sim_time_s, Clock::time_point now = Clock::now());

 private:
  double total_sim_s_;
  std::optional<double> first_sim_s_;
  Clock::time_point first_wall_;
};

}  // namespace swarm
