#include "process/progress.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace swarm {

std::string wall_duration_text(double seconds) {
  char text[48];
  if (!(seconds >= 0) || !std::isfinite(seconds)) return "?";
  if (seconds < 60) {
    std::snprintf(text, sizeof text, "%.1f s", seconds);
  } else if (seconds < 3600) {
    const long s = std::lround(seconds);
    std::snprintf(text, sizeof text, "%ld min %02ld s", s / 60, s % 60);
  } else {
    const long m = std::lround(seconds / 60);
    std::snprintf(text, sizeof text, "%ld h %02ld min", m / 60, m % 60);
  }
  return text;
}

std::string progress_text(double sim_time_s, double total_sim_s, double sim_elapsed_s, double wall_elapsed_s) {
  char text[96];
  std::string out;
  if (total_sim_s > 0) {
    const double percent = std::clamp(100.0 * sim_time_s / total_sim_s, 0.0, 100.0);
    std::snprintf(text, sizeof text, "t=%7.2f / %.2f s (%.0f%%)", sim_time_s, total_sim_s, std::floor(percent));
  } else {
    std::snprintf(text, sizeof text, "t=%7.2f s", sim_time_s);
  }
  out = text;
  if (!(wall_elapsed_s > 0) || !(sim_elapsed_s > 0)) return out;
  const double speed = sim_elapsed_s / wall_elapsed_s;
  std::snprintf(text, sizeof text, "  %.*fx real time", speed < 10 ? 2 : 1, speed);
  out += text;
  if (total_sim_s > 0) out += "  " + wall_duration_text(std::max(0.0, total_sim_s - sim_time_s) / speed) + " wall left";
  return out;
}

std::string ProgressMeter::line(double sim_time_s, Clock::time_point now) {
  if (!first_sim_s_) {
    first_sim_s_ = sim_time_s;
    first_wall_ = now;
  }
  return progress_text(sim_time_s, total_sim_s_, sim_time_s - *first_sim_s_,
                       std::chrono::duration<double>(now - first_wall_).count());
}

}  // namespace swarm
