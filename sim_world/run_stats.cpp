#include "sim_world/run_stats.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

namespace swarm {

double percentile(std::vector<float> v, double p) {
  if (v.empty()) return std::nan("");
  const auto k = static_cast<std::size_t>(std::clamp(p, 0.0, 1.0) * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

void SimRunStats::count_commands(const CommandInbox& inbox) {
  for (const VehicleId id : inbox.vehicles()) {
    commands_received[id] = inbox.received(id);
    commands_refused[id] = inbox.refused_non_finite(id);
  }
  commands_refused_foreign_partition = inbox.refused_foreign();
  commands_dropped_unverified = inbox.dropped_unverified();
}

void SimRunStats::count_pacing(const RealtimePacer& pacer) {
  real_time_factor_min_1s = pacer.min_window_factor();
  slow_windows = pacer.slow_windows();
  late_ticks = pacer.late_ticks();
  slipped_s = pacer.slipped_s();
  longest_burst_ticks = pacer.longest_burst();
}

std::string stats_json(const SimRunStats& s) {
  using Json = nlohmann::ordered_json;
  auto number = [](double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); };
  const double max_latency =
      s.latencies_ms.empty() ? std::nan("") : *std::max_element(s.latencies_ms.begin(), s.latencies_ms.end());
  Json o;
  o["scenario"] = s.scenario;
  o["clock"] = s.clock;
  if (!s.provenance.is_null()) o["provenance"] = s.provenance;
  o["sim_time_s"] = s.sim_time_s;
  o["wall_time_s"] = s.wall_time_s;
  o["states_published"] = s.states_published;
  o["retransmissions"] = s.retransmissions;
  o["tick_wakeups_avoided"] = s.tick_wakeups_avoided;
  o["ticks_advanced_by_listener"] = s.ticks_advanced_by_listener;
  o["recorder_timeouts"] = s.recorder_timeouts;
  o["real_time_factor"] = number(s.real_time_factor());
  o["real_time_factor_min_1s"] = number(s.real_time_factor_min_1s);
  o["slow_windows"] = s.slow_windows;
  o["late_ticks"] = s.late_ticks;
  o["slipped_s"] = s.slipped_s;
  o["longest_burst_ticks"] = s.longest_burst_ticks;
  o["collisions"] = s.collisions;
  o["latency_ms"] = {{"count", s.latencies_ms.size()},
                     {"p50", number(percentile(s.latencies_ms, 0.5))},
                     {"p99", number(percentile(s.latencies_ms, 0.99))},
                     {"max", number(max_latency)}};
  Json received = Json::object(), refused = Json::object();
  for (const auto& [id, n] : s.commands_received) received[std::to_string(id)] = n;
  for (const auto& [id, n] : s.commands_refused) refused[std::to_string(id)] = n;
  o["commands_received"] = received;
  o["commands_refused"] = refused;
  o["commands_refused_foreign_partition"] = s.commands_refused_foreign_partition;
  o["commands_dropped_unverified"] = s.commands_dropped_unverified;
  o["command_samples"] = {{"single", s.command_samples_single}, {"batch", s.command_samples_batch}};
  if (s.simulated_faults) {
    const LinkFaultCounters& c = s.simulated_faults->counters;
    o["simulated_faults"] = {{"state_faults", s.simulated_faults->state_faults},
                             {"command_faults", s.simulated_faults->command_faults},
                             {"states_lost", c.states_lost},
                             {"neighbours_stale", c.neighbours_stale},
                             {"commands_sent", c.commands_sent},
                             {"commands_lost", c.commands_lost},
                             {"commands_applied", c.commands_applied},
                             {"answers_not_commanding", c.answers_not_commanding}};
  }
  return o.dump(2) + "\n";
}

bool write_stats(const std::string& path, const SimRunStats& stats) {
  std::ofstream out(path);
  if (!out) {
    spdlog::error("cannot write stats to {}", path);
    return false;
  }
  out << stats_json(stats);
  return true;
}

}  // namespace swarm
